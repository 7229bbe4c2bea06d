// A static occupancy-grid world prepared for fast ray casting and clearance queries.
#pragma once

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/geometry/types.hpp"

#include <cstdint>
#include <vector>

namespace situated::geometry {

struct GridWorldConfig {
  // Cell value at or above which a cell is solid (blocks rays and the robot); unknown (-1) cells
  // are always solid, so unexplored space counts as walls. 1..100.
  int occupied_threshold = 0;  // cell value (0..100 scale)
};

// occupied_threshold 65: in a map_server scale-mode map a value v means
// occ = free_thresh + v/100 * (occupied_thresh - free_thresh); with map_saver's default
// thresholds (0.25, 0.65) v = 65 is occ = 0.51, a pixel darker than mid-grey, i.e. a cell more
// likely occupied than free. Trinary maps hold only -1/0/100, so any threshold 1..100 gives the
// same walls there.
GridWorldConfig grid_world_config_defaults();

// The grid plus precomputed acceleration data:
//  * the exact Euclidean distance transform (cell centre to nearest solid cell centre) over the
//    grid plus a one-cell solid border, so everything outside the grid is solid; it is 0 at
//    solid cells, serves as the solid mask, gives clearance queries an O(1) early-out and lets
//    ray casts jump through empty space;
//  * per row, the distance to the nearest solid cell on the left and on the right of each cell,
//    which makes the exact clearance of a point O(rows searched).
// Solid geometry is the union of the solid cells' squares and the region outside the grid.
class GridWorld {
 public:
  // Throws std::invalid_argument on an inconsistent grid (size, data length, resolution) or a
  // threshold outside 1..100.
  explicit GridWorld(OccupancyGrid grid, const GridWorldConfig& config = grid_world_config_defaults());

  const OccupancyGrid& grid() const { return grid_; }
  const GridWorldConfig& config() const { return config_; }
  Bounds bounds() const { return grid_.bounds(); }

  // Whether a cell value blocks rays and the robot under this world's threshold.
  bool blocks(std::int8_t value) const {
    return value < 0 || static_cast<int>(value) >= config_.occupied_threshold;
  }
  // Whether cell (cx, cy) is solid; cells outside the grid are solid (cx, cy in -1..size).
  bool cell_solid(int cx, int cy) const { return distance_cells_[padded_index(cx, cy)] == 0.0f; }
  // Whether the world point lies in a solid cell or outside the grid.
  bool is_solid(const Eigen::Ref<const Vec2>& p) const;

  // Amanatides-Woo traversal from origin along the world-frame angle: the distance, in m, to
  // where the ray enters the first solid cell (or leaves the grid). 0 when the origin is solid.
  RayHit raycast(const Eigen::Ref<const Vec2>& origin, double angle, double max_range) const;

  // The exact distance, in m, from p to the nearest solid cell square or the outside of the
  // grid, capped at search_radius; 0 when p is in a solid cell.
  double clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const;

  // The distance, in m, from the centre of cell (cx, cy) to the centre of the nearest solid cell
  // (the border outside the grid included): the distance transform.
  double centre_distance(int cx, int cy) const {
    return static_cast<double>(distance_cells_[padded_index(cx, cy)]) * grid_.resolution;
  }

 private:
  RayHit raycast_grid_frame(double gx, double gy, double dx, double dy, double max_cells) const;
  std::size_t padded_index(int cx, int cy) const {
    return static_cast<std::size_t>(cy + 1) * stride_ + static_cast<std::size_t>(cx + 1);
  }

  OccupancyGrid grid_;
  GridWorldConfig config_;
  std::size_t stride_ = 0;                    // width + 2
  // (width + 2) x (height + 2) with a solid border ring: the distance transform, cells; 0 exactly
  // at solid cells, so it doubles as the solid mask.
  std::vector<float> distance_cells_;
  std::vector<std::uint16_t> left_gap_;       // width x height, cells to nearest solid at or left
  std::vector<std::uint16_t> right_gap_;      // width x height, cells to nearest solid at or right
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  double inv_resolution_ = 20.0;              // cells/m
};

}  // namespace situated::geometry
