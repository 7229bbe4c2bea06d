#include "situated/geometry/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace situated::geometry {

Vec2 OccupancyGrid::world_to_grid(const Eigen::Ref<const Vec2>& p) const {
  // Rotate the offset from the origin into the grid frame, then scale to cells.
  const double c = std::cos(origin.theta);
  const double s = std::sin(origin.theta);
  const double wx = p.x() - origin.x;
  const double wy = p.y() - origin.y;
  return Vec2((c * wx + s * wy) / resolution, (-s * wx + c * wy) / resolution);
}

Vec2 OccupancyGrid::grid_to_world(const Eigen::Ref<const Vec2>& g) const {
  // Scale to metres, rotate into the world frame, translate by the origin.
  const double c = std::cos(origin.theta);
  const double s = std::sin(origin.theta);
  const double gx = g.x() * resolution;
  const double gy = g.y() * resolution;
  return Vec2(origin.x + c * gx - s * gy, origin.y + s * gx + c * gy);
}

std::optional<CellIndex> OccupancyGrid::world_to_cell(const Eigen::Ref<const Vec2>& p) const {
  const Vec2 g = world_to_grid(p);
  const double fx = std::floor(g.x());
  const double fy = std::floor(g.y());
  if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(width) &&
        fy < static_cast<double>(height))) {
    return std::nullopt;
  }
  return CellIndex{static_cast<int>(fx), static_cast<int>(fy)};
}

Vec2 OccupancyGrid::cell_centre(int cx, int cy) const {
  return grid_to_world(Vec2(static_cast<double>(cx) + 0.5, static_cast<double>(cy) + 0.5));
}

Bounds OccupancyGrid::bounds() const {
  const double w = static_cast<double>(width);
  const double h = static_cast<double>(height);
  const Vec2 corners[4] = {grid_to_world(Vec2(0.0, 0.0)), grid_to_world(Vec2(w, 0.0)),
                           grid_to_world(Vec2(0.0, h)), grid_to_world(Vec2(w, h))};
  Bounds b{corners[0], corners[0]};
  for (const Vec2& c : corners) {
    b.min = b.min.cwiseMin(c);
    b.max = b.max.cwiseMax(c);
  }
  return b;
}

OccupancyGrid make_grid(int width, int height, double resolution, std::int8_t fill) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("make_grid: size must be positive");
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("make_grid: resolution must be positive");
  }
  OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.data.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
  return g;
}

}  // namespace situated::geometry
