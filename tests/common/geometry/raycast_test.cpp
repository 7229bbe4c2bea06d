#include "situated/geometry/grid_world.hpp"
#include "situated/geometry/polygon_world.hpp"
#include "situated/geometry/rasterize.hpp"
#include "situated/geometry/world.hpp"

#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace situated::geometry {
namespace {

using test::poly;
using test::rect;
constexpr double kPi = std::numbers::pi;

// A 5 x 5 m grid at 0.05 m with a one-cell wall around it and a wall column at x = 3.00..3.05.
OccupancyGrid walled_grid() {
  OccupancyGrid g = make_grid(100, 100, 0.05);
  for (int i = 0; i < 100; ++i) {
    g.at(i, 0) = g.at(i, 99) = g.at(0, i) = g.at(99, i) = kCellOccupied;
    if (i >= 20 && i < 80) g.at(60, i) = kCellOccupied;
  }
  return g;
}

TEST(GeoPolygonRaycast, AxisAlignedWalls) {
  const PolygonWorld w(rect(0.0, 0.0, 4.0, 3.0), {});
  const Vec2 o(1.0, 1.0);
  EXPECT_NEAR(w.raycast(o, 0.0, 10.0).distance, 3.0, 1e-12);
  EXPECT_NEAR(w.raycast(o, kPi / 2, 10.0).distance, 2.0, 1e-12);
  EXPECT_NEAR(w.raycast(o, kPi, 10.0).distance, 1.0, 1e-12);
  EXPECT_NEAR(w.raycast(o, -kPi / 2, 10.0).distance, 1.0, 1e-12);
  EXPECT_TRUE(w.raycast(o, 0.0, 10.0).hit);
}

TEST(GeoPolygonRaycast, FortyFiveDegreesIntoACorner) {
  // Either winding of the boundary works.
  const PolygonWorld w(poly({{0, 0}, {0, 4}, {4, 4}, {4, 0}}), {});
  const RayHit h = w.raycast(Vec2(1.0, 1.0), kPi / 4, 10.0);
  EXPECT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.0 * std::numbers::sqrt2, 1e-12);
}

TEST(GeoPolygonRaycast, MaxRangeWithoutHit) {
  const PolygonWorld w(rect(0.0, 0.0, 4.0, 3.0), {});
  const RayHit h = w.raycast(Vec2(1.0, 1.0), 0.0, 2.5);
  EXPECT_FALSE(h.hit);
  EXPECT_DOUBLE_EQ(h.distance, 2.5);
  // The wall exactly at max range still counts as a hit.
  EXPECT_TRUE(w.raycast(Vec2(1.0, 1.0), 0.0, 3.0).hit);
}

TEST(GeoPolygonRaycast, ObstacleAndOriginInsideSolid) {
  const PolygonWorld w(rect(0.0, 0.0, 6.0, 4.0), {rect(3.0, 1.0, 4.0, 3.0)});
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0).distance, 2.0, 1e-12);
  // Behind the obstacle the far wall.
  EXPECT_NEAR(w.raycast(Vec2(5.0, 2.0), 0.0, 10.0).distance, 1.0, 1e-12);
  // Inside the obstacle: the first crossing leaves solid space -> 0.
  const RayHit inside = w.raycast(Vec2(3.5, 2.0), 0.0, 10.0);
  EXPECT_TRUE(inside.hit);
  EXPECT_DOUBLE_EQ(inside.distance, 0.0);
  // Outside the boundary, looking in.
  EXPECT_DOUBLE_EQ(w.raycast(Vec2(-1.0, 2.0), 0.0, 10.0).distance, 0.0);
  EXPECT_TRUE(w.is_solid(Vec2(3.5, 2.0)));
  EXPECT_TRUE(w.is_solid(Vec2(-1.0, 2.0)));
  EXPECT_FALSE(w.is_solid(Vec2(1.0, 2.0)));
}

TEST(GeoPolygonRaycast, RayThroughAVertexHitsIt) {
  // Diamond obstacle with a vertex at (3, 2), hit head-on along y = 2.
  const PolygonWorld w(rect(0.0, 0.0, 6.0, 4.0), {poly({{3, 2}, {4, 1}, {5, 2}, {4, 3}})});
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0).distance, 2.0, 1e-12);
  // Grazing the top vertex (4, 3) from the left along y = 3: touches it.
  EXPECT_NEAR(w.raycast(Vec2(1.0, 3.0), 0.0, 10.0).distance, 3.0, 1e-12);
}

TEST(GeoGridRaycast, AxisAlignedWall) {
  const GridWorld g(walled_grid());
  // From the centre of cell (20, 50) to the wall column starting at x = 3.00.
  const RayHit h = g.raycast(Vec2(1.025, 2.525), 0.0, 10.0);
  EXPECT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.0 - 1.025, 1e-9);
  // Up to the top border row starting at y = 4.95.
  EXPECT_NEAR(g.raycast(Vec2(1.025, 2.525), kPi / 2, 10.0).distance, 4.95 - 2.525, 1e-9);
  // Left to the border column ending at x = 0.05.
  EXPECT_NEAR(g.raycast(Vec2(1.025, 2.525), kPi, 10.0).distance, 1.025 - 0.05, 1e-9);
}

TEST(GeoGridRaycast, FortyFiveDegreesIntoACorner) {
  // Free interior 0.05..4.95; from (1, 1) at 45 degrees the ray meets the corner (4.95, 4.95).
  const GridWorld g(walled_grid());
  OccupancyGrid open = walled_grid();
  for (int i = 20; i < 80; ++i) open.at(60, i) = kCellFree;
  const GridWorld go(open);
  const RayHit h = go.raycast(Vec2(1.0, 1.0), kPi / 4, 10.0);
  EXPECT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.95 * std::numbers::sqrt2, 1e-9);
}

TEST(GeoGridRaycast, MaxRangeOriginSolidAndOutside) {
  const GridWorld g(walled_grid());
  const RayHit miss = g.raycast(Vec2(1.025, 2.525), 0.0, 1.0);
  EXPECT_FALSE(miss.hit);
  EXPECT_DOUBLE_EQ(miss.distance, 1.0);
  // In a wall cell or outside the grid: 0.
  EXPECT_DOUBLE_EQ(g.raycast(Vec2(3.02, 2.5), kPi, 10.0).distance, 0.0);
  EXPECT_DOUBLE_EQ(g.raycast(Vec2(-1.0, 2.5), 0.0, 10.0).distance, 0.0);
  // Everything beyond the grid is solid: a grid with no walls ends at its edge.
  const GridWorld empty(make_grid(10, 10, 0.1));
  EXPECT_NEAR(empty.raycast(Vec2(0.25, 0.5), 0.0, 10.0).distance, 0.75, 1e-9);
}

TEST(GeoGridRaycast, UnknownBlocksAndThresholdApplies) {
  OccupancyGrid grid = make_grid(20, 1, 0.1);
  grid.at(10, 0) = kCellUnknown;
  grid.at(5, 0) = 50;
  // 50 is below the default threshold (65): free; unknown is solid.
  EXPECT_NEAR(GridWorld(grid).raycast(Vec2(0.05, 0.05), 0.0, 10.0).distance, 0.95, 1e-9);
  GridWorldConfig strict = grid_world_config_defaults();
  strict.occupied_threshold = 50;
  EXPECT_NEAR(GridWorld(grid, strict).raycast(Vec2(0.05, 0.05), 0.0, 10.0).distance, 0.45, 1e-9);
}

TEST(GeoGridRaycast, RotatedOrigin) {
  // The walled grid turned by 90 degrees about the world origin: the wall column now runs along
  // the world's -y direction at world y = -3.00.
  OccupancyGrid grid = walled_grid();
  grid.origin = Pose2{0.0, 0.0, kPi / 2};
  const GridWorld g(grid);
  // Grid point (1.025, 2.525) is world (-2.525, 1.025).
  const Vec2 o = grid.grid_to_world(Vec2(1.025 / 0.05, 2.525 / 0.05));
  EXPECT_NEAR(o.x(), -2.525, 1e-12);
  EXPECT_NEAR(o.y(), 1.025, 1e-12);
  EXPECT_NEAR(g.raycast(o, kPi / 2, 10.0).distance, 3.0 - 1.025, 1e-9);
}

TEST(GeoGridRaycast, SkippingEmptySpaceMatchesCellByCellTraversal) {
  // A large open grid with sparse pillars: long rays take the skip path. Compare against a
  // reference traversal that samples the ray densely.
  OccupancyGrid grid = make_grid(400, 300, 0.02);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cx(0, 399), cy(0, 299);
  for (int k = 0; k < 60; ++k) {
    const int x = cx(rng), y = cy(rng);
    for (int dy = 0; dy < 3; ++dy)
      for (int dx = 0; dx < 3; ++dx)
        if (grid.in_bounds(x + dx, y + dy)) grid.at(x + dx, y + dy) = kCellOccupied;
  }
  const GridWorld g(grid);
  std::uniform_real_distribution<double> ux(0.0, 8.0), uy(0.0, 6.0), ua(-kPi, kPi);
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 o(ux(rng), uy(rng));
    if (g.is_solid(o)) continue;
    const double a = ua(rng);
    const RayHit h = g.raycast(o, a, 20.0);
    ASSERT_TRUE(h.hit);
    // Just before the hit the ray is free, just after it is solid.
    const Vec2 d(std::cos(a), std::sin(a));
    for (double t = 0.0; t < h.distance - 1e-6; t += 0.002) ASSERT_FALSE(g.is_solid(o + t * d)) << t;
    EXPECT_TRUE(g.is_solid(o + (h.distance + 1e-7) * d));
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(GeoGridAndPolygon, RasterizedWorldAgreesWithPolygons) {
  // Walls at odd angles and offsets, so no edge lines up with the cells.
  const PolygonWorld pw(poly({{0.013, 0.021}, {4.507, 0.3}, {4.2, 3.1}, {2.0, 3.6}, {-0.2, 2.9}}),
                        {poly({{1.0037, 1.0011}, {1.6071, 1.0011}, {1.6071, 2.0093}, {1.0037, 2.0093}}),
                         poly({{2.6, 2.0}, {3.4, 2.05}, {3.0, 2.6}}),
                         poly({{3.0, 0.6}, {3.4, 1.0}, {3.0, 1.4}, {2.6, 1.0}})});
  for (double res : {0.01, 0.02}) {
    SCOPED_TRACE(res);
    const GridWorld gw(rasterize(pw, res, 0.05));
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> ux(0.0, 4.5), uy(0.0, 3.6), ua(-kPi, kPi);
    int rays = 0;
    int off = 0;
    while (rays < 5000) {
      const Vec2 o(ux(rng), uy(rng));
      if (pw.clearance(o, 0.05) < 0.05) continue;
      const double a = ua(rng);
      const RayHit hp = pw.raycast(o, a, 5.0);
      const RayHit hg = gw.raycast(o, a, 5.0);
      ++rays;
      const Vec2 d(std::cos(a), std::sin(a));
      // Each hit point lies on the other world's surface: the grid's within half a cell
      // diagonal (0.71 cells) of a polygon wall, since the solid cell it enters has a solid
      // centre; the polygon's within 1.5 cells of a solid cell (more than 0.71 near corners,
      // where no cell centre falls inside the tip).
      ASSERT_TRUE(hp.hit);
      ASSERT_TRUE(hg.hit);
      EXPECT_LT(pw.clearance(o + hg.distance * d, 1.0), 0.75 * res) << o.transpose() << " at " << a;
      EXPECT_LT(gw.clearance(o + hp.distance * d, 1.0), 1.5 * res) << o.transpose() << " at " << a;
      // Ranges agree within 2 cells except for rays grazing a wall or a corner at a shallow
      // angle, where a fraction of a cell across the ray becomes metres along it (~1% here).
      if (std::abs(hp.distance - hg.distance) > 2.0 * res) ++off;
    }
    EXPECT_LT(off, rays * 3 / 100) << off << " of " << rays << " rays differ by more than 2 cells";
  }
}

// A world with many obstacles, so that the bucket grid is used; compared with the same world
// testing every segment.
std::vector<Polygon> many_obstacles() {
  std::vector<Polygon> obs;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.5, 9.0), uy(0.5, 7.0), us(0.1, 0.5), ua(0.0, kPi);
  for (int k = 0; k < 40; ++k) {
    const double x = ux(rng), y = uy(rng), s = us(rng), a = ua(rng);
    const double c = std::cos(a) * s, sn = std::sin(a) * s;
    // A rotated triangle or square.
    if (k % 2 == 0) obs.push_back(poly({{x + c, y + sn}, {x - sn, y + c}, {x - c, y - sn}, {x + sn, y - c}}));
    else obs.push_back(poly({{x + c, y + sn}, {x - sn, y + c}, {x - c, y - sn}}));
  }
  return obs;
}

TEST(GeoPolygonBuckets, SameAnswersAsTestingEverySegment) {
  PolygonWorldConfig brute = polygon_world_config_defaults();
  brute.min_segments_for_buckets = 1 << 30;
  PolygonWorldConfig buckets = polygon_world_config_defaults();
  buckets.min_segments_for_buckets = 0;
  buckets.bucket_size_m = 0.37;  // not a divisor of anything
  const Polygon boundary = poly({{0, 0}, {10, 0}, {10, 8}, {5, 6}, {0, 8}});
  const PolygonWorld a(boundary, many_obstacles(), brute);
  const PolygonWorld b(boundary, many_obstacles(), buckets);
  ASSERT_FALSE(a.uses_buckets());
  ASSERT_TRUE(b.uses_buckets());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-1.0, 11.0), uy(-1.0, 9.0), ua(-kPi, kPi), ur(0.1, 12.0);
  for (int k = 0; k < 20000; ++k) {
    const Vec2 o(ux(rng), uy(rng));
    const double angle = ua(rng);
    const double range = ur(rng);
    ASSERT_EQ(a.is_solid(o), b.is_solid(o)) << o.transpose();
    const RayHit ha = a.raycast(o, angle, range);
    const RayHit hb = b.raycast(o, angle, range);
    ASSERT_EQ(ha.hit, hb.hit) << o.transpose() << " " << angle;
    ASSERT_DOUBLE_EQ(ha.distance, hb.distance) << o.transpose() << " " << angle;
    ASSERT_DOUBLE_EQ(a.clearance(o, range), b.clearance(o, range)) << o.transpose();
  }
}

TEST(GeoWorld, DispatchesToEitherKind) {
  const World pw(test::small_room());
  const World gw = World::from_grid(rasterize(test::small_room(), 0.02, 0.0));
  EXPECT_TRUE(pw.is_polygons());
  EXPECT_TRUE(gw.is_grid());
  EXPECT_NE(gw.grid(), nullptr);
  EXPECT_EQ(gw.polygons(), nullptr);
  EXPECT_NEAR(pw.raycast(Vec2(0.5, 0.5), 0.0, 10.0), 2.0, 1e-12);
  EXPECT_NEAR(gw.raycast(Vec2(0.5, 0.5), 0.0, 10.0), 2.0, 0.02);
  Eigen::VectorXd angles(3), out(3);
  angles << 0.0, kPi / 2, kPi;
  pw.raycast_fan(Vec2(0.5, 0.5), angles, 10.0, out);
  EXPECT_NEAR(out[0], 2.0, 1e-12);
  EXPECT_NEAR(out[1], 2.5, 1e-12);
  EXPECT_NEAR(out[2], 0.5, 1e-12);
}

}  // namespace
}  // namespace situated::geometry
