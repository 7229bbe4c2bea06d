#include "situated/geometry/distance_transform.hpp"
#include "situated/geometry/grid_world.hpp"
#include "situated/geometry/polygon_world.hpp"
#include "situated/geometry/world.hpp"

#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace situated::geometry {
namespace {

using test::poly;
using test::rect;

OccupancyGrid random_grid(int w, int h, double res, unsigned seed) {
  OccupancyGrid g = make_grid(w, h, res);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> v(0, 99);
  for (auto& c : g.data) {
    const int r = v(rng);
    c = r < 4 ? kCellOccupied : (r < 6 ? kCellUnknown : (r < 8 ? std::int8_t{40} : kCellFree));
  }
  return g;
}

// Brute force: distance from grid point (gx, gy) (cells) to every solid square and to the
// outside of the grid.
double brute_grid_clearance_cells(const GridWorld& world, double gx, double gy) {
  const OccupancyGrid& g = world.grid();
  double best = std::min({gx, gy, g.width - gx, g.height - gy});
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!world.cell_solid(x, y)) continue;
      const double dx = std::max({0.0, x - gx, gx - (x + 1)});
      const double dy = std::max({0.0, y - gy, gy - (y + 1)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

TEST(GeoDistanceTransform, MatchesBruteForce) {
  const int w = 37, h = 23;
  std::vector<std::uint8_t> sites(static_cast<std::size_t>(w * h), 0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> v(0, 29);
  for (auto& s : sites) s = v(rng) == 0 ? 1 : 0;
  const std::vector<double> d = squared_distance_transform(sites, w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int sy = 0; sy < h; ++sy)
        for (int sx = 0; sx < w; ++sx)
          if (sites[static_cast<std::size_t>(sy * w + sx)] != 0)
            best = std::min(best, double((sx - x) * (sx - x) + (sy - y) * (sy - y)));
      ASSERT_DOUBLE_EQ(d[static_cast<std::size_t>(y * w + x)], best) << x << "," << y;
    }
  }
  // No site at all: infinity everywhere.
  const std::vector<double> none = squared_distance_transform(std::vector<std::uint8_t>(12, 0), 4, 3);
  for (double x : none) EXPECT_TRUE(std::isinf(x));
}

TEST(GeoGridClearance, MatchesBruteForce) {
  for (double yaw : {0.0, 0.3}) {
    OccupancyGrid grid = random_grid(40, 30, 0.1, 9);
    grid.origin = Pose2{-1.0, 2.0, yaw};
    const GridWorld world(grid);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> ux(-0.5, 40.5), uy(-0.5, 30.5), ur(0.05, 2.0);
    for (int k = 0; k < 3000; ++k) {
      const Vec2 gp(ux(rng), uy(rng));
      const Vec2 p = grid.grid_to_world(gp);
      const double radius = ur(rng);
      const double got = world.clearance(p, radius);
      const bool outside = gp.x() < 0 || gp.y() < 0 || gp.x() >= 40 || gp.y() >= 30;
      const double want =
          outside ? 0.0 : std::min(radius, brute_grid_clearance_cells(world, gp.x(), gp.y()) * 0.1);
      ASSERT_NEAR(got, want, 1e-9) << "grid point " << gp.transpose() << " radius " << radius;
    }
  }
}

TEST(GeoGridClearance, DistanceTransformIsCentreToCentre) {
  OccupancyGrid grid = make_grid(9, 7, 0.5);
  grid.at(4, 3) = kCellOccupied;
  const GridWorld world(grid);
  EXPECT_DOUBLE_EQ(world.centre_distance(4, 3), 0.0);
  EXPECT_DOUBLE_EQ(world.centre_distance(5, 3), 0.5);
  EXPECT_NEAR(world.centre_distance(5, 4), 0.5 * std::numbers::sqrt2, 1e-6);
  // The border ring counts: cell (0, 3) is one cell from the outside.
  EXPECT_DOUBLE_EQ(world.centre_distance(0, 3), 0.5);
}

// Brute force for polygon worlds: distance to every edge, zero inside solid space.
double brute_polygon_clearance(const Polygon& boundary, const std::vector<Polygon>& obstacles,
                               const Vec2& p, double radius) {
  bool solid = !point_in_polygon(boundary, p);
  double best = point_polygon_boundary_distance(boundary, p);
  for (const Polygon& o : obstacles) {
    solid = solid || point_in_polygon(o, p);
    best = std::min(best, point_polygon_boundary_distance(o, p));
  }
  return solid ? 0.0 : std::min(best, radius);
}

TEST(GeoPolygonClearance, MatchesBruteForce) {
  const Polygon boundary = poly({{0, 0}, {6, 0}, {6, 4}, {3, 2.5}, {0, 4}});
  const std::vector<Polygon> obstacles = {rect(1, 1, 2, 2), poly({{4, 0.5}, {5, 0.5}, {4.5, 1.5}}),
                                          rect(1.5, 1.5, 2.5, 2.2)};  // overlaps the first
  for (int min_segments : {1 << 30, 0}) {
    PolygonWorldConfig config = polygon_world_config_defaults();
    config.min_segments_for_buckets = min_segments;
    const PolygonWorld world(boundary, obstacles, config);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> ux(-0.5, 6.5), uy(-0.5, 4.5), ur(0.05, 3.0);
    for (int k = 0; k < 5000; ++k) {
      const Vec2 p(ux(rng), uy(rng));
      const double radius = ur(rng);
      ASSERT_NEAR(world.clearance(p, radius), brute_polygon_clearance(boundary, obstacles, p, radius), 1e-12)
          << p.transpose() << " buckets " << world.uses_buckets();
    }
  }
}

TEST(GeoWorldClearance, CombinesStaticMapAndObstacles) {
  World world(PolygonWorld(rect(0, 0, 10, 10), {}));
  const Vec2 p(5.0, 5.0);
  EXPECT_DOUBLE_EQ(world.clearance(p, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(world.clearance(p, 1.0), 1.0);  // capped
  TemporaryObstacle c;
  c.id = 1;
  c.shape = ObstacleShape::kCircle;
  c.centre = Vec2(7.0, 5.0);
  c.radius = 0.5;
  world.add_obstacle(c);
  EXPECT_NEAR(world.clearance(p, 10.0), 1.5, 1e-12);
  TemporaryObstacle b;
  b.id = 2;
  b.shape = ObstacleShape::kBox;
  b.centre = Vec2(5.0, 3.0);
  b.size_x = 2.0;
  b.size_y = 1.0;
  b.yaw = std::numbers::pi / 2;  // now 1 m along x, 2 m along y: top edge at y = 4
  world.add_obstacle(b);
  EXPECT_NEAR(world.clearance(p, 10.0), 1.0, 1e-12);
  EXPECT_TRUE(world.is_free(p, 0.99));
  EXPECT_TRUE(world.is_free(p, 1.0));  // touching is not overlapping
  EXPECT_FALSE(world.is_free(p, 1.01));
  EXPECT_DOUBLE_EQ(world.clearance(Vec2(5.0, 3.5), 1.0), 0.0);
  EXPECT_FALSE(world.is_free(Vec2(5.0, 3.5), 0.0));
  EXPECT_TRUE(world.is_solid(Vec2(7.0, 5.2)));
}

TEST(GeoWorldClearance, GridWorldWithObstacle) {
  OccupancyGrid grid = make_grid(100, 100, 0.05);  // 5 x 5 m, no walls: the edge is solid
  World world = World::from_grid(grid);
  EXPECT_NEAR(world.clearance(Vec2(2.5, 2.5), 10.0), 2.5, 1e-9);
  TemporaryObstacle c;
  c.id = 4;
  c.centre = Vec2(2.5, 3.5);
  c.radius = 0.25;
  world.add_obstacle(c);
  EXPECT_NEAR(world.clearance(Vec2(2.5, 2.5), 10.0), 0.75, 1e-9);
  EXPECT_FALSE(world.is_free(Vec2(2.5, 3.0), 0.3));
  EXPECT_TRUE(world.is_free(Vec2(2.5, 3.0), 0.2));
}

}  // namespace
}  // namespace situated::geometry
