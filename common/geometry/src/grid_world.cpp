#include "situated/geometry/grid_world.hpp"

#include "situated/geometry/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace situated::geometry {
namespace {

// Largest grid width: the per-row gaps to the nearest solid cell (at most width + 1, counting
// the border column) are stored as 16-bit values.
constexpr int kMaxGridWidth = 65534;

// The distance from any point of a cell to any other cell's square is at least the distance
// between their centres minus this, cells (half a diagonal at each end).
constexpr double kCellDiagonal = std::numbers::sqrt2;

// Ray casts jump ahead through empty space only when the jump is at least this long, cells;
// shorter jumps (a floor() and a restart) cost more than the cell steps they save (measured:
// 4 is slower than 8 on 0.05 m and 0.01 m room maps).
constexpr double kMinSkipCells = 8.0;

// Jumps stop this far short of the guaranteed-empty distance, cells, so rounding never lands
// a jump inside a solid cell.
constexpr double kSkipMarginCells = 1e-6;

// Relative error allowed for distances stored as float (sqrt of an integer rounded to 24 bits
// is within 6e-8; 1e-6 leaves room).
constexpr double kStoredDistanceRelativeError = 1e-6;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

GridWorldConfig grid_world_config_defaults() {
  GridWorldConfig c;
  c.occupied_threshold = 65;
  return c;
}

GridWorld::GridWorld(OccupancyGrid grid, const GridWorldConfig& config)
    : grid_(std::move(grid)), config_(config) {
  if (grid_.width <= 0 || grid_.height <= 0) {
    throw std::invalid_argument("GridWorld: grid size must be positive, got " +
                                std::to_string(grid_.width) + " x " + std::to_string(grid_.height));
  }
  if (grid_.width > kMaxGridWidth) {
    throw std::invalid_argument("GridWorld: grid wider than " + std::to_string(kMaxGridWidth) +
                                " cells");
  }
  const std::size_t w = static_cast<std::size_t>(grid_.width);
  const std::size_t h = static_cast<std::size_t>(grid_.height);
  if (grid_.data.size() != w * h) {
    throw std::invalid_argument("GridWorld: data has " + std::to_string(grid_.data.size()) +
                                " cells, width * height is " + std::to_string(w * h));
  }
  if (!(grid_.resolution > 0.0) || !std::isfinite(grid_.resolution)) {
    throw std::invalid_argument("GridWorld: resolution must be positive and finite");
  }
  if (!std::isfinite(grid_.origin.x) || !std::isfinite(grid_.origin.y) ||
      !std::isfinite(grid_.origin.theta)) {
    throw std::invalid_argument("GridWorld: origin must be finite");
  }
  if (config_.occupied_threshold < 1 || config_.occupied_threshold > 100) {
    throw std::invalid_argument("GridWorld: occupied_threshold must be in 1..100, got " +
                                std::to_string(config_.occupied_threshold));
  }
  cos_yaw_ = std::cos(grid_.origin.theta);
  sin_yaw_ = std::sin(grid_.origin.theta);
  inv_resolution_ = 1.0 / grid_.resolution;

  // Solid mask with a one-cell solid border around the grid.
  stride_ = w + 2;
  std::vector<std::uint8_t> solid(stride_ * (h + 2), 1);
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      solid[(y + 1) * stride_ + x + 1] = blocks(grid_.data[y * w + x]) ? 1 : 0;
    }
  }

  // Distance transform of the padded mask, in cells (exactly 0 at solid cells, >= 1 elsewhere).
  const std::vector<double> sq =
      squared_distance_transform(solid, static_cast<int>(stride_), grid_.height + 2);
  distance_cells_.resize(sq.size());
  for (std::size_t k = 0; k < sq.size(); ++k) distance_cells_[k] = static_cast<float>(std::sqrt(sq[k]));

  // Per row: cells to the nearest solid cell at or left of / at or right of each cell.
  left_gap_.resize(w * h);
  right_gap_.resize(w * h);
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* row = &solid[(y + 1) * stride_];  // row[0] and row[w + 1] are border
    std::size_t last = 0;
    for (std::size_t x = 0; x < w; ++x) {
      if (row[x + 1] != 0) last = x + 1;
      left_gap_[y * w + x] = static_cast<std::uint16_t>(x + 1 - last);
    }
    last = w + 1;
    for (std::size_t x = w; x-- > 0;) {
      if (row[x + 1] != 0) last = x + 1;
      right_gap_[y * w + x] = static_cast<std::uint16_t>(last - (x + 1));
    }
  }
}

bool GridWorld::is_solid(const Eigen::Ref<const Vec2>& p) const {
  const Vec2 g = grid_.world_to_grid(p);
  if (!(g.x() >= 0.0 && g.y() >= 0.0 && g.x() < static_cast<double>(grid_.width) &&
        g.y() < static_cast<double>(grid_.height))) {
    return true;
  }
  return cell_solid(static_cast<int>(g.x()), static_cast<int>(g.y()));
}

RayHit GridWorld::raycast(const Eigen::Ref<const Vec2>& origin, double angle,
                          double max_range) const {
  // Origin and direction in the grid frame, in cells.
  const double wx = origin.x() - grid_.origin.x;
  const double wy = origin.y() - grid_.origin.y;
  const double gx = (cos_yaw_ * wx + sin_yaw_ * wy) * inv_resolution_;
  const double gy = (-sin_yaw_ * wx + cos_yaw_ * wy) * inv_resolution_;
  if (!std::isfinite(angle)) throw std::invalid_argument("GridWorld::raycast: angle is not finite");
  const double a = angle - grid_.origin.theta;
  const RayHit cells = raycast_grid_frame(gx, gy, std::cos(a), std::sin(a), max_range * inv_resolution_);
  if (!cells.hit) return RayHit{max_range, false};
  return RayHit{std::min(cells.distance * grid_.resolution, max_range), true};
}

RayHit GridWorld::raycast_grid_frame(double gx, double gy, double dx, double dy,
                                     double max_cells) const {
  const double w = static_cast<double>(grid_.width);
  const double h = static_cast<double>(grid_.height);
  if (!(gx >= 0.0 && gy >= 0.0 && gx < w && gy < h)) return RayHit{0.0, true};

  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const std::ptrdiff_t index_step_x = step_x;
  const std::ptrdiff_t index_step_y = step_y * static_cast<std::ptrdiff_t>(stride_);
  const double t_delta_x = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  const float* distance = distance_cells_.data();

  std::ptrdiff_t index = 0;
  double t_max_x = kInf;
  double t_max_y = kInf;
  // (Re)start the traversal at ray parameter t (cells): the cell holding the point and the ray
  // parameters of its next x and y cell boundaries.
  auto start_at = [&](double t) {
    const double px = gx + t * dx;
    const double py = gy + t * dy;
    const double fx = std::floor(px);
    const double fy = std::floor(py);
    index = (static_cast<std::ptrdiff_t>(fy) + 1) * static_cast<std::ptrdiff_t>(stride_) +
            static_cast<std::ptrdiff_t>(fx) + 1;
    if (dx > 0.0) t_max_x = t + (fx + 1.0 - px) * t_delta_x;
    else if (dx < 0.0) t_max_x = t + (px - fx) * t_delta_x;
    if (dy > 0.0) t_max_y = t + (fy + 1.0 - py) * t_delta_y;
    else if (dy < 0.0) t_max_y = t + (py - fy) * t_delta_y;
  };

  // Centre distance (cells) from which a cell allows a jump of at least kMinSkipCells.
  const float skip_from = static_cast<float>(kMinSkipCells + kCellDiagonal + kSkipMarginCells);
  constexpr double kShrink = 1.0 - kStoredDistanceRelativeError;
  start_at(0.0);
  float d = distance[index];
  if (d == 0.0f) return RayHit{0.0, true};
  double t = 0.0;
  while (true) {
    // Empty-space skip: every point of this free cell is at least d - sqrt(2) from solid.
    if (d >= skip_from) {
      t += static_cast<double>(d) * kShrink - kCellDiagonal - kSkipMarginCells;
      if (t > max_cells) return RayHit{max_cells, false};
      start_at(t);
      d = distance[index];
      if (d == 0.0f) return RayHit{t, true};  // only through rounding; conservative
      continue;
    }
    // Amanatides-Woo step into the next cell across the nearer boundary.
    const bool across_x = t_max_x < t_max_y;
    t = across_x ? t_max_x : t_max_y;
    t_max_x += across_x ? t_delta_x : 0.0;
    t_max_y += across_x ? 0.0 : t_delta_y;
    index += across_x ? index_step_x : index_step_y;
    if (t > max_cells) return RayHit{max_cells, false};
    d = distance[index];
    if (d == 0.0f) return RayHit{t, true};
  }
}

double GridWorld::clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const {
  if (!(search_radius > 0.0)) return 0.0;
  const Vec2 g = grid_.world_to_grid(p);
  const double gx = g.x();
  const double gy = g.y();
  const double w = static_cast<double>(grid_.width);
  const double h = static_cast<double>(grid_.height);
  if (!(gx >= 0.0 && gy >= 0.0 && gx < w && gy < h)) return 0.0;
  const int cx = static_cast<int>(gx);
  const int cy = static_cast<int>(gy);
  if (cell_solid(cx, cy)) return 0.0;

  // Early out and upper bound from the distance transform (cells): every solid square is at
  // least d - sqrt(2) away, and the nearest centre's square at most d + sqrt(2)/2.
  const double radius = search_radius * inv_resolution_;
  const std::size_t width = static_cast<std::size_t>(grid_.width);
  const double d = static_cast<double>(distance_cells_[padded_index(cx, cy)]);
  if (d * (1.0 - kStoredDistanceRelativeError) - kCellDiagonal >= radius) return search_radius;
  double best = std::min(radius, d * (1.0 + kStoredDistanceRelativeError) + 0.5 * kCellDiagonal);
  // Outside the grid below and above (left and right are in the row gaps).
  best = std::min({best, gy, h - gy});

  // Distance from p to the nearest solid square of row r: only the nearest solid cell on each
  // side of p's column can be nearest, at horizontal gap dx and vertical gap dy.
  auto row_distance = [&](int r, double dy) {
    const std::size_t k = static_cast<std::size_t>(r) * width + static_cast<std::size_t>(cx);
    double dx_left = 0.0;
    if (left_gap_[k] != 0) dx_left = gx - static_cast<double>(cx - left_gap_[k] + 1);
    double dx_right = 0.0;
    if (right_gap_[k] != 0) dx_right = static_cast<double>(cx + right_gap_[k]) - gx;
    const double dx = std::min(dx_left, dx_right);
    return std::sqrt(dx * dx + dy * dy);
  };

  best = std::min(best, row_distance(cy, 0.0));
  // Rows below, then above, until the vertical gap alone exceeds the best distance.
  for (int r = cy - 1; r >= 0; --r) {
    const double dy = gy - static_cast<double>(r + 1);
    if (dy >= best) break;
    best = std::min(best, row_distance(r, dy));
  }
  for (int r = cy + 1; r < grid_.height; ++r) {
    const double dy = static_cast<double>(r) - gy;
    if (dy >= best) break;
    best = std::min(best, row_distance(r, dy));
  }
  return std::min(best * grid_.resolution, search_radius);
}

}  // namespace situated::geometry
