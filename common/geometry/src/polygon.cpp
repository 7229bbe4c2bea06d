#include "situated/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace situated::geometry {

double signed_area(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon) {
  // Shoelace formula.
  const Eigen::Index n = polygon.cols();
  double twice = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    twice += polygon(0, i) * polygon(1, j) - polygon(0, j) * polygon(1, i);
  }
  return 0.5 * twice;
}

bool point_in_polygon(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon,
                      const Eigen::Ref<const Vec2>& p) {
  // Even-odd rule: count edges crossing the ray from p toward +x (half-open in y).
  const Eigen::Index n = polygon.cols();
  bool inside = false;
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    const double xi = polygon(0, i);
    const double yi = polygon(1, i);
    const double xj = polygon(0, j);
    const double yj = polygon(1, j);
    if ((yi > p.y()) != (yj > p.y())) {
      const double x_cross = xi + (p.y() - yi) * (xj - xi) / (yj - yi);
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double point_segment_distance(const Eigen::Ref<const Vec2>& p, const Eigen::Ref<const Vec2>& a,
                              const Eigen::Ref<const Vec2>& b) {
  // Project p onto the segment, clamp to its ends.
  const Vec2 e = b - a;
  const double len_sq = e.squaredNorm();
  double s = len_sq > 0.0 ? (p - a).dot(e) / len_sq : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 q = a + s * e;
  return (p - q).norm();
}

double point_polygon_boundary_distance(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon,
                                       const Eigen::Ref<const Vec2>& p) {
  const Eigen::Index n = polygon.cols();
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a = polygon.col(i);
    const Vec2 b = polygon.col((i + 1) % n);
    best = std::min(best, point_segment_distance(p, a, b));
  }
  return best;
}

namespace {

// Sign of the orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear.
int orientation(const Eigen::Ref<const Vec2>& a, const Eigen::Ref<const Vec2>& b,
                const Eigen::Ref<const Vec2>& c) {
  const Vec2 ab = b - a;
  const Vec2 ac = c - a;
  const double v = cross2(ab, ac);
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

bool on_segment(const Eigen::Ref<const Vec2>& a, const Eigen::Ref<const Vec2>& b,
                const Eigen::Ref<const Vec2>& p) {
  return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}

}  // namespace

bool segments_intersect(const Eigen::Ref<const Vec2>& a0, const Eigen::Ref<const Vec2>& a1,
                        const Eigen::Ref<const Vec2>& b0, const Eigen::Ref<const Vec2>& b1) {
  // Orientation test, with the collinear cases checked by bounding boxes.
  const int o1 = orientation(a0, a1, b0);
  const int o2 = orientation(a0, a1, b1);
  const int o3 = orientation(b0, b1, a0);
  const int o4 = orientation(b0, b1, a1);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a0, a1, b0)) return true;
  if (o2 == 0 && on_segment(a0, a1, b1)) return true;
  if (o3 == 0 && on_segment(b0, b1, a0)) return true;
  if (o4 == 0 && on_segment(b0, b1, a1)) return true;
  return false;
}

bool is_simple_polygon(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon) {
  const Eigen::Index n = polygon.cols();
  if (n < 3) return false;
  for (Eigen::Index i = 0; i < n; ++i) {
    if ((polygon.col(i) - polygon.col((i + 1) % n)).squaredNorm() == 0.0) return false;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a0 = polygon.col(i);
    const Vec2 a1 = polygon.col((i + 1) % n);
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const Vec2 b0 = polygon.col(j);
      const Vec2 b1 = polygon.col((j + 1) % n);
      if (adjacent) {
        // Adjacent edges share one vertex; they must not overlap beyond it.
        const Vec2 shared = j == i + 1 ? a1 : a0;
        const Vec2 other_a = j == i + 1 ? a0 : a1;
        const Vec2 other_b = j == i + 1 ? b1 : b0;
        const Vec2 da = other_a - shared;
        const Vec2 db = other_b - shared;
        if (cross2(da, db) == 0.0 && da.dot(db) > 0.0) return false;
        continue;
      }
      if (segments_intersect(a0, a1, b0, b1)) return false;
    }
  }
  return true;
}

Bounds polygon_bounds(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon) {
  Bounds b;
  b.min = polygon.rowwise().minCoeff();
  b.max = polygon.rowwise().maxCoeff();
  return b;
}

}  // namespace situated::geometry
