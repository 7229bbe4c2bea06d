// An occupancy grid with the conventions of nav_msgs/OccupancyGrid.
#pragma once

#include "situated/geometry/types.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace situated::geometry {

// Cell values, as nav_msgs/OccupancyGrid and nav2's map_server use them.
inline constexpr std::int8_t kCellUnknown = -1;
inline constexpr std::int8_t kCellFree = 0;
inline constexpr std::int8_t kCellOccupied = 100;

// Integer cell coordinates: (column, row) with row 0 at the bottom of the map.
struct CellIndex {
  int x = 0;  // column
  int y = 0;  // row, 0 = lowest row
};

// A rectangular grid of cells. data is row-major starting at the lower-left cell (row 0 is the
// lowest row), values -1 unknown, 0 free, 100 occupied, 1..99 in between (map_server scale
// mode). origin is the pose of the lower-left corner of cell (0, 0) in the world frame; the
// grid's x axis points along origin.theta (map_server's origin yaw).
struct OccupancyGrid {
  int width = 0;                  // cells
  int height = 0;                 // cells
  double resolution = 0.05;       // m/cell
  Pose2 origin;                   // m, m, rad: lower-left corner of cell (0, 0)
  std::vector<std::int8_t> data;  // width * height values, row-major from the lower-left

  bool in_bounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(cx);
  }
  std::int8_t at(int cx, int cy) const { return data[index(cx, cy)]; }
  std::int8_t& at(int cx, int cy) { return data[index(cx, cy)]; }

  // World point -> continuous grid coordinates in cells (cell (i, j) spans [i, i+1) x [j, j+1)).
  Vec2 world_to_grid(const Eigen::Ref<const Vec2>& p) const;
  // Continuous grid coordinates in cells -> world point.
  Vec2 grid_to_world(const Eigen::Ref<const Vec2>& g) const;
  // The cell containing a world point, or nullopt when the point is outside the grid.
  std::optional<CellIndex> world_to_cell(const Eigen::Ref<const Vec2>& p) const;
  // The world position of a cell's centre (the cell need not be inside the grid).
  Vec2 cell_centre(int cx, int cy) const;
  // The world-frame axis-aligned box around the whole grid.
  Bounds bounds() const;
};

// An empty grid (every cell free) of the given size, with the origin at (0, 0, 0).
OccupancyGrid make_grid(int width, int height, double resolution, std::int8_t fill = kCellFree);

}  // namespace situated::geometry
