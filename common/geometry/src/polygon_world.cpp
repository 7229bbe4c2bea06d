#include "situated/geometry/polygon_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace situated::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Segments are registered in every bucket they come within this distance of, m, so rounding in
// the bucket arithmetic never drops one.
constexpr double kBucketPadding = 1e-7;

// A first crossing that leaves solid space must precede the first entering one by more than
// this, m, for the origin to count as solid: rays through a vertex hit both of its edges.
constexpr double kCrossingTieTolerance = 1e-9;

// Upper limit on the bucket count; beyond it buckets grow. 4M buckets ~ 16 MB of offsets.
constexpr double kMaxBuckets = 4.0e6;

void validate_polygon(const Polygon& p, const std::string& what) {
  if (p.cols() < 3) {
    throw std::invalid_argument("PolygonWorld: " + what + " has " + std::to_string(p.cols()) +
                                " vertices, needs at least 3");
  }
  if (!p.allFinite()) throw std::invalid_argument("PolygonWorld: " + what + " has a non-finite vertex");
  if (signed_area(p) == 0.0) throw std::invalid_argument("PolygonWorld: " + what + " has zero area");
}

// The polygon with its vertex order reversed if needed so its signed area has the given sign.
Polygon oriented(const Polygon& p, bool counter_clockwise) {
  const bool is_ccw = signed_area(p) > 0.0;
  if (is_ccw == counter_clockwise) return p;
  return p.rowwise().reverse();
}

}  // namespace

PolygonWorldConfig polygon_world_config_defaults() {
  PolygonWorldConfig c;
  c.bucket_size_m = 0.5;
  c.min_segments_for_buckets = 32;
  return c;
}

PolygonWorld::PolygonWorld(Polygon boundary, std::vector<Polygon> obstacles,
                           const PolygonWorldConfig& config)
    : config_(config) {
  if (!(config_.bucket_size_m > 0.0) || !std::isfinite(config_.bucket_size_m)) {
    throw std::invalid_argument("PolygonWorld: bucket_size_m must be positive");
  }
  validate_polygon(boundary, "boundary");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    validate_polygon(obstacles[i], "obstacle " + std::to_string(i));
  }
  // Free space on the left of every segment: boundary counter-clockwise, obstacles clockwise.
  boundary_ = oriented(boundary, true);
  obstacles_.reserve(obstacles.size());
  for (const Polygon& o : obstacles) obstacles_.push_back(oriented(o, false));

  bounds_ = polygon_bounds(boundary_);
  auto add_polygon = [&](const Polygon& p) {
    const Eigen::Index n = p.cols();
    for (Eigen::Index i = 0; i < n; ++i) {
      segments_.push_back(Segment{p.col(i), p.col((i + 1) % n)});
    }
    const Bounds b = polygon_bounds(p);
    bounds_.min = bounds_.min.cwiseMin(b.min);
    bounds_.max = bounds_.max.cwiseMax(b.max);
  };
  add_polygon(boundary_);
  for (const Polygon& o : obstacles_) add_polygon(o);

  const std::size_t n = segments_.size();
  ax_.resize(n);
  ay_.resize(n);
  ex_.resize(n);
  ey_.resize(n);
  inv_len_sq_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e = segments_[i].b - segments_[i].a;
    ax_[i] = segments_[i].a.x();
    ay_[i] = segments_[i].a.y();
    ex_[i] = e.x();
    ey_[i] = e.y();
    const double len_sq = e.squaredNorm();
    inv_len_sq_[i] = len_sq > 0.0 ? 1.0 / len_sq : 0.0;
  }

  use_buckets_ = static_cast<long long>(n) >= static_cast<long long>(config_.min_segments_for_buckets);
  if (use_buckets_) build_buckets();
}

void PolygonWorld::build_buckets() {
  bucket_size_ = config_.bucket_size_m;
  const double w = std::max(bounds_.width(), bucket_size_);
  const double h = std::max(bounds_.height(), bucket_size_);
  // Grow the buckets until the grid stays within the bucket budget.
  while ((w / bucket_size_ + 1.0) * (h / bucket_size_ + 1.0) > kMaxBuckets) bucket_size_ *= 2.0;
  inv_bucket_size_ = 1.0 / bucket_size_;
  nbx_ = std::max(1, static_cast<int>(std::ceil(bounds_.width() * inv_bucket_size_)));
  nby_ = std::max(1, static_cast<int>(std::ceil(bounds_.height() * inv_bucket_size_)));
  const std::size_t nb = static_cast<std::size_t>(nbx_) * static_cast<std::size_t>(nby_);

  // Bucket index range of a coordinate interval, clamped to the grid.
  auto range = [&](double lo, double hi, double origin, int count, int& first, int& last) {
    first = static_cast<int>(std::floor((lo - kBucketPadding - origin) * inv_bucket_size_));
    last = static_cast<int>(std::floor((hi + kBucketPadding - origin) * inv_bucket_size_));
    first = std::clamp(first, 0, count - 1);
    last = std::clamp(last, 0, count - 1);
  };
  // Whether segment s comes within the padding of bucket (i, j): the box corners do not all lie
  // strictly on one side of the segment's line (the bounding boxes already overlap).
  auto touches = [&](std::size_t s, int i, int j) {
    const double x0 = bounds_.min.x() + i * bucket_size_ - kBucketPadding;
    const double y0 = bounds_.min.y() + j * bucket_size_ - kBucketPadding;
    const double x1 = bounds_.min.x() + (i + 1) * bucket_size_ + kBucketPadding;
    const double y1 = bounds_.min.y() + (j + 1) * bucket_size_ + kBucketPadding;
    const double cx[4] = {x0, x1, x0, x1};
    const double cy[4] = {y0, y0, y1, y1};
    int positive = 0;
    int negative = 0;
    for (int k = 0; k < 4; ++k) {
      const double side = ex_[s] * (cy[k] - ay_[s]) - ey_[s] * (cx[k] - ax_[s]);
      if (side >= 0.0) ++positive;
      if (side <= 0.0) ++negative;
    }
    return positive > 0 && negative > 0;
  };

  // Two passes over the segments: count per bucket, then fill (compressed rows).
  bucket_start_.assign(nb + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t k = 0; k < nb; ++k) bucket_start_[k + 1] += bucket_start_[k];
      bucket_items_.resize(bucket_start_[nb]);
      fill.assign(bucket_start_.begin(), bucket_start_.end() - 1);
    }
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
      range(std::min(ax_[s], ax_[s] + ex_[s]), std::max(ax_[s], ax_[s] + ex_[s]), bounds_.min.x(),
            nbx_, i0, i1);
      range(std::min(ay_[s], ay_[s] + ey_[s]), std::max(ay_[s], ay_[s] + ey_[s]), bounds_.min.y(),
            nby_, j0, j1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          if (!touches(s, i, j)) continue;
          const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nbx_) +
                                static_cast<std::size_t>(i);
          if (pass == 0) ++bucket_start_[k + 1];
          else bucket_items_[fill[k]++] = static_cast<std::uint32_t>(s);
        }
      }
    }
  }
}

int PolygonWorld::winding_all(double px, double py) const {
  // Winding number of the oriented segments around p, from crossings of the ray toward +x.
  int w = 0;
  const std::size_t n = ax_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double ay = ay_[i];
    const double by = ay + ey_[i];
    if ((ay > py) != (by > py)) {
      const double x_cross = ax_[i] + (py - ay) * ex_[i] / ey_[i];
      if (x_cross > px) w += ey_[i] > 0.0 ? 1 : -1;
    }
  }
  return w;
}

int PolygonWorld::winding_buckets(double px, double py) const {
  // The same crossings, found in the buckets of p's row right of p; each counted only in the
  // bucket whose half-open x range holds the crossing.
  if (!(px >= bounds_.min.x() && px <= bounds_.max.x() && py >= bounds_.min.y() &&
        py <= bounds_.max.y())) {
    return 0;
  }
  const int j = std::min(nby_ - 1, static_cast<int>((py - bounds_.min.y()) * inv_bucket_size_));
  const int i_first = std::min(nbx_ - 1, static_cast<int>((px - bounds_.min.x()) * inv_bucket_size_));
  int w = 0;
  for (int i = i_first; i < nbx_; ++i) {
    const double x_lo = bounds_.min.x() + i * bucket_size_;
    const double x_hi = i + 1 == nbx_ ? kInf : bounds_.min.x() + (i + 1) * bucket_size_;
    const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nbx_) +
                          static_cast<std::size_t>(i);
    for (std::uint32_t m = bucket_start_[k]; m < bucket_start_[k + 1]; ++m) {
      const std::uint32_t s = bucket_items_[m];
      const double ay = ay_[s];
      const double by = ay + ey_[s];
      if ((ay > py) != (by > py)) {
        const double x_cross = ax_[s] + (py - ay) * ex_[s] / ey_[s];
        if (x_cross > px && (i == i_first || x_cross >= x_lo) && x_cross < x_hi) {
          w += ey_[s] > 0.0 ? 1 : -1;
        }
      }
    }
  }
  return w;
}

bool PolygonWorld::is_solid(const Eigen::Ref<const Vec2>& p) const {
  const int w = use_buckets_ ? winding_buckets(p.x(), p.y()) : winding_all(p.x(), p.y());
  return w != 1;
}

inline void PolygonWorld::test_segment(std::uint32_t i, double ox, double oy, double dx, double dy,
                                       double max_range, double& t_enter, double& t_leave) const {
  // Solve o + t d = a + s e: t = cross(w, e) / cross(d, e), s = cross(w, d) / cross(d, e), w = a - o.
  // The range tests run on the numerators scaled by the denominator's sign, so only hits divide.
  const double denom = dx * ey_[i] - dy * ex_[i];
  const double wx = ax_[i] - ox;
  const double wy = ay_[i] - oy;
  const double sign = denom > 0.0 ? 1.0 : -1.0;
  const double abs_denom = sign * denom;
  const double tn = sign * (wx * ey_[i] - wy * ex_[i]);
  const double sn = sign * (wx * dy - wy * dx);
  if (!(abs_denom > 0.0 && tn >= 0.0 && sn >= 0.0 && sn <= abs_denom && tn <= max_range * abs_denom)) return;
  const double t = tn / abs_denom;
  // cross(d, e) > 0: d points to the right of the segment, into solid space.
  if (denom > 0.0) t_enter = std::min(t_enter, t);
  else t_leave = std::min(t_leave, t);
}

namespace {

RayHit classify(double t_enter, double t_leave, double max_range) {
  // Leaving solid before entering any: the origin is solid.
  if (t_leave < t_enter - kCrossingTieTolerance) return RayHit{0.0, true};
  if (t_enter <= max_range) return RayHit{t_enter, true};
  return RayHit{max_range, false};
}

}  // namespace

RayHit PolygonWorld::raycast(const Eigen::Ref<const Vec2>& origin, double angle,
                             double max_range) const {
  if (!std::isfinite(angle)) throw std::invalid_argument("PolygonWorld::raycast: angle is not finite");
  const double dx = std::cos(angle);
  const double dy = std::sin(angle);
  const double ox = origin.x();
  const double oy = origin.y();
  if (use_buckets_) return raycast_buckets(ox, oy, dx, dy, max_range);
  double t_enter = kInf;
  double t_leave = kInf;
  const std::uint32_t n = static_cast<std::uint32_t>(ax_.size());
  for (std::uint32_t i = 0; i < n; ++i) test_segment(i, ox, oy, dx, dy, max_range, t_enter, t_leave);
  return classify(t_enter, t_leave, max_range);
}

RayHit PolygonWorld::raycast_buckets(double ox, double oy, double dx, double dy,
                                     double max_range) const {
  const double min_x = bounds_.min.x();
  const double min_y = bounds_.min.y();
  // Where the ray enters the bounds box (slab method); nothing to hit if it never does.
  double t0 = 0.0;
  double t1 = max_range;
  auto slab = [&](double o, double d, double lo, double hi) {
    if (d == 0.0) return o >= lo && o <= hi;
    double ta = (lo - o) / d;
    double tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  if (!slab(ox, dx, min_x, bounds_.max.x()) || !slab(oy, dy, min_y, bounds_.max.y())) {
    return RayHit{max_range, false};
  }

  // Bucket DDA from the entry point.
  const double px = ox + t0 * dx;
  const double py = oy + t0 * dy;
  int i = std::clamp(static_cast<int>(std::floor((px - min_x) * inv_bucket_size_)), 0, nbx_ - 1);
  int j = std::clamp(static_cast<int>(std::floor((py - min_y) * inv_bucket_size_)), 0, nby_ - 1);
  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const double t_delta_x = dx != 0.0 ? bucket_size_ / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0.0 ? bucket_size_ / std::abs(dy) : kInf;
  double t_max_x = kInf;
  double t_max_y = kInf;
  if (dx != 0.0) t_max_x = (min_x + (i + (dx > 0.0 ? 1 : 0)) * bucket_size_ - ox) / dx;
  if (dy != 0.0) t_max_y = (min_y + (j + (dy > 0.0 ? 1 : 0)) * bucket_size_ - oy) / dy;

  double t_enter = kInf;
  double t_leave = kInf;
  while (true) {
    const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nbx_) +
                          static_cast<std::size_t>(i);
    for (std::uint32_t m = bucket_start_[k]; m < bucket_start_[k + 1]; ++m) {
      test_segment(bucket_items_[m], ox, oy, dx, dy, max_range, t_enter, t_leave);
    }
    // Every crossing before this bucket's exit has been seen once one is found before it.
    const double t_exit = std::min(t_max_x, t_max_y);
    if (std::min(t_enter, t_leave) <= t_exit || t_exit > max_range) break;
    if (t_max_x < t_max_y) {
      i += step_x;
      t_max_x += t_delta_x;
      if (i < 0 || i >= nbx_) break;
    } else {
      j += step_y;
      t_max_y += t_delta_y;
      if (j < 0 || j >= nby_) break;
    }
  }
  return classify(t_enter, t_leave, max_range);
}

double PolygonWorld::min_distance_sq_buckets(double px, double py, double best_sq) const {
  // Rings of buckets around p's bucket, until a ring is farther than the best distance.
  const int ci = std::clamp(static_cast<int>((px - bounds_.min.x()) * inv_bucket_size_), 0, nbx_ - 1);
  const int cj = std::clamp(static_cast<int>((py - bounds_.min.y()) * inv_bucket_size_), 0, nby_ - 1);
  const int max_ring = std::max({ci, nbx_ - 1 - ci, cj, nby_ - 1 - cj});
  auto visit = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nbx_ || j >= nby_) return;
    const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nbx_) +
                          static_cast<std::size_t>(i);
    for (std::uint32_t m = bucket_start_[k]; m < bucket_start_[k + 1]; ++m) {
      const std::uint32_t s = bucket_items_[m];
      // Squared distance from p to the segment: clamp the projection onto it.
      const double wx = px - ax_[s];
      const double wy = py - ay_[s];
      const double u = std::clamp((wx * ex_[s] + wy * ey_[s]) * inv_len_sq_[s], 0.0, 1.0);
      const double qx = wx - u * ex_[s];
      const double qy = wy - u * ey_[s];
      best_sq = std::min(best_sq, qx * qx + qy * qy);
    }
  };
  for (int ring = 0; ring <= max_ring; ++ring) {
    const double gap = static_cast<double>(ring - 1) * bucket_size_;
    if (ring > 0 && gap * gap >= best_sq) break;
    if (ring == 0) {
      visit(ci, cj);
      continue;
    }
    for (int i = ci - ring; i <= ci + ring; ++i) {
      visit(i, cj - ring);
      visit(i, cj + ring);
    }
    for (int j = cj - ring + 1; j <= cj + ring - 1; ++j) {
      visit(ci - ring, j);
      visit(ci + ring, j);
    }
  }
  return best_sq;
}

double PolygonWorld::clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const {
  if (!(search_radius > 0.0)) return 0.0;
  const double px = p.x();
  const double py = p.y();
  double best_sq = search_radius * search_radius;
  if (use_buckets_) {
    if (winding_buckets(px, py) != 1) return 0.0;
    best_sq = min_distance_sq_buckets(px, py, best_sq);
    return std::min(std::sqrt(best_sq), search_radius);
  }
  // One pass over all segments: winding number and nearest distance together.
  int w = 0;
  const std::size_t n = ax_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double ay = ay_[i];
    const double by = ay + ey_[i];
    if ((ay > py) != (by > py)) {
      const double x_cross = ax_[i] + (py - ay) * ex_[i] / ey_[i];
      if (x_cross > px) w += ey_[i] > 0.0 ? 1 : -1;
    }
    // Squared distance from p to the segment: clamp the projection onto it.
    const double wx = px - ax_[i];
    const double wy = py - ay;
    const double u = std::clamp((wx * ex_[i] + wy * ey_[i]) * inv_len_sq_[i], 0.0, 1.0);
    const double qx = wx - u * ex_[i];
    const double qy = wy - u * ey_[i];
    best_sq = std::min(best_sq, qx * qx + qy * qy);
  }
  if (w != 1) return 0.0;
  return std::min(std::sqrt(best_sq), search_radius);
}

}  // namespace situated::geometry
