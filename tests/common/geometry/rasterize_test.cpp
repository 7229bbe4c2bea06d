#include "situated/geometry/rasterize.hpp"

#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace situated::geometry {
namespace {

using test::rect;

TEST(GeoRasterize, SizeOriginAndCells) {
  const PolygonWorld w(rect(0.0, 0.0, 4.0, 3.0), {rect(1.0, 1.0, 2.0, 2.0)});
  const OccupancyGrid g = rasterize(w, 0.1, 0.2);
  EXPECT_EQ(g.width, 44);
  EXPECT_EQ(g.height, 34);
  EXPECT_DOUBLE_EQ(g.resolution, 0.1);
  EXPECT_NEAR(g.origin.x, -0.2, 1e-12);
  EXPECT_NEAR(g.origin.y, -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(g.origin.theta, 0.0);
  ASSERT_EQ(g.data.size(), 44u * 34u);
  // Margin cells are outside the boundary: occupied.
  EXPECT_EQ(g.at(0, 0), kCellOccupied);
  EXPECT_EQ(g.at(1, 10), kCellOccupied);
  // Inside the room: free; inside the obstacle (1.0..2.0 -> cells 12..21): occupied.
  EXPECT_EQ(g.at(2, 2), kCellFree);
  EXPECT_EQ(g.at(12, 12), kCellOccupied);
  EXPECT_EQ(g.at(21, 21), kCellOccupied);
  EXPECT_EQ(g.at(22, 21), kCellFree);
  EXPECT_EQ(g.at(11, 15), kCellFree);
  // Exactly 40 x 30 room cells minus 10 x 10 obstacle cells are free.
  std::size_t free = 0;
  for (auto v : g.data) free += v == kCellFree ? 1 : 0;
  EXPECT_EQ(free, 40u * 30u - 100u);
}

TEST(GeoRasterize, CellCentreRuleMatchesIsSolid) {
  const PolygonWorld w = test::small_room();
  const OccupancyGrid g = rasterize(w, 0.013, 0.05);
  for (int y = 0; y < g.height; y += 3) {
    for (int x = 0; x < g.width; x += 3) {
      const Vec2 c = g.cell_centre(x, y);
      ASSERT_EQ(g.at(x, y) == kCellOccupied, w.is_solid(c)) << c.transpose();
    }
  }
}

TEST(GeoRasterize, RejectsBadArguments) {
  const PolygonWorld w(rect(0.0, 0.0, 1.0, 1.0), {});
  EXPECT_THROW(rasterize(w, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(rasterize(w, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(rasterize(w, 1e-6, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace situated::geometry
