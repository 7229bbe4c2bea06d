// Small worlds shared by the geometry tests.
#pragma once

#include "situated/geometry/polygon.hpp"
#include "situated/geometry/polygon_world.hpp"

#include <initializer_list>
#include <utility>
#include <vector>

namespace situated::geometry::test {

inline Polygon poly(std::initializer_list<std::pair<double, double>> pts) {
  Polygon p(2, static_cast<Eigen::Index>(pts.size()));
  Eigen::Index i = 0;
  for (const auto& [x, y] : pts) p.col(i++) << x, y;
  return p;
}

inline Polygon rect(double x0, double y0, double x1, double y1) {
  return poly({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

// A 4 x 3 m room with two blocks and a triangle.
inline PolygonWorld small_room(const PolygonWorldConfig& config = polygon_world_config_defaults()) {
  return PolygonWorld(rect(0.0, 0.0, 4.0, 3.0),
                      {rect(1.0, 1.0, 1.6, 2.0), rect(2.5, 0.4, 3.3, 0.9),
                       poly({{2.6, 2.0}, {3.4, 2.0}, {3.0, 2.6}})},
                      config);
}

}  // namespace situated::geometry::test
