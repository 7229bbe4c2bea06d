#include "situated/geometry/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace situated::geometry {
namespace {

// Cell counts within this fraction of a whole number are not rounded up to the next one:
// a 4 m world at 0.01 m is 400 cells, not 401 from 4/0.01 = 400.00000000000006.
constexpr double kCellCountSlack = 1e-9;

// Largest grid produced, cells (nav_msgs/OccupancyGrid data is indexed by int32).
constexpr double kMaxCells = 2147483647.0;

}  // namespace

OccupancyGrid rasterize(const PolygonWorld& world, double resolution, double margin) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("rasterize: resolution must be positive and finite");
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("rasterize: margin must be non-negative and finite");
  }
  const Bounds b = world.bounds();
  const double wcells = std::ceil((b.width() + 2.0 * margin) / resolution - kCellCountSlack);
  const double hcells = std::ceil((b.height() + 2.0 * margin) / resolution - kCellCountSlack);
  if (std::max(wcells, 1.0) * std::max(hcells, 1.0) > kMaxCells) {
    throw std::invalid_argument("rasterize: grid would exceed 2^31 cells");
  }
  OccupancyGrid g;
  g.width = std::max(1, static_cast<int>(wcells));
  g.height = std::max(1, static_cast<int>(hcells));
  g.resolution = resolution;
  g.origin = Pose2{b.min.x() - margin, b.min.y() - margin, 0.0};
  g.data.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), kCellOccupied);

  const std::vector<Segment>& segs = world.segments();
  std::vector<std::pair<double, int>> crossings;  // x, winding change
  for (int row = 0; row < g.height; ++row) {
    const double y = g.origin.y + (static_cast<double>(row) + 0.5) * resolution;
    // Crossings of the row's centre line, as PolygonWorld::is_solid counts them (half-open).
    crossings.clear();
    int total = 0;
    for (const Segment& s : segs) {
      const double ay = s.a.y();
      const double by = s.b.y();
      if ((ay > y) == (by > y)) continue;
      const double ex = s.b.x() - s.a.x();
      const double ey = by - ay;
      const int delta = ey > 0.0 ? 1 : -1;
      crossings.emplace_back(s.a.x() + (y - ay) * ex / ey, delta);
      total += delta;
    }
    std::sort(crossings.begin(), crossings.end());
    // Winding number at a centre = sum of the changes of crossings strictly to its right;
    // free exactly where it is 1.
    std::size_t k = 0;
    int passed = 0;
    std::int8_t* out = &g.data[static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width)];
    for (int col = 0; col < g.width; ++col) {
      const double x = g.origin.x + (static_cast<double>(col) + 0.5) * resolution;
      while (k < crossings.size() && crossings[k].first <= x) passed += crossings[k++].second;
      out[col] = total - passed == 1 ? kCellFree : kCellOccupied;
    }
  }
  return g;
}

}  // namespace situated::geometry
