// Polygon world -> occupancy grid.
#pragma once

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/geometry/polygon_world.hpp"

namespace situated::geometry {

// A grid covering the world's bounds plus margin (m) on every side, origin yaw 0, at resolution
// (m/cell). A cell is kCellOccupied when its centre is solid (outside the boundary or inside an
// obstacle), else kCellFree. Throws std::invalid_argument for a non-positive resolution, a
// negative margin, or a grid of more than 2^31 cells.
OccupancyGrid rasterize(const PolygonWorld& world, double resolution, double margin);

}  // namespace situated::geometry
