#include "situated/geometry/free_pose.hpp"
#include "situated/geometry/rasterize.hpp"

#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace situated::geometry {
namespace {

using test::rect;

// A small room (x 0..2) and a large one (x 2.3..10), separated by a wall from top to bottom.
PolygonWorld two_rooms() {
  return PolygonWorld(rect(0.0, 0.0, 10.0, 4.0), {rect(2.0, -1.0, 2.3, 5.0)});
}

TEST(GeoFreeRegions, LargestRegionFirst) {
  const World w(two_rooms());
  const FreeRegions r = free_regions(w, 0.2, 0.1);
  ASSERT_EQ(r.region_sizes.size(), 2u);
  EXPECT_GT(r.region_sizes[0], r.region_sizes[1]);
  EXPECT_EQ(r.region_at(Vec2(6.0, 2.0)), 0);
  EXPECT_EQ(r.region_at(Vec2(1.0, 2.0)), 1);
  EXPECT_EQ(r.region_at(Vec2(2.15, 2.0)), -1);  // the wall
}

TEST(GeoPickFreePose, ReproducibleAndInTheLargestRegion) {
  const World w(two_rooms());
  const Pose2 a = pick_free_pose(w, 0.25, 1234);
  const Pose2 b = pick_free_pose(w, 0.25, 1234);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
  std::set<std::pair<double, double>> distinct;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const Pose2 p = pick_free_pose(w, 0.25, seed);
    EXPECT_GT(p.x, 2.3 + 0.25 - 1e-9) << "seed " << seed << " picked the small room";
    EXPECT_TRUE(w.is_free(p.position(), 0.25));
    distinct.insert({p.x, p.y});
  }
  EXPECT_GT(distinct.size(), 40u);
}

TEST(GeoPickFreePose, WorksOnGridsAndRespectsClearance) {
  const World w = World::from_grid(rasterize(two_rooms(), 0.05, 0.1));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Pose2 p = pick_free_pose(w, 0.3, seed);
    EXPECT_GE(w.clearance(p.position(), 1.0), 0.3 - 1e-9);
    EXPECT_GT(p.x, 2.3);
  }
}

TEST(GeoPickFreePose, HeadsTowardTheMostOpenDirection) {
  // A corridor 1 m wide, 10 m long along x: the most open direction is along it.
  const World w(PolygonWorld(rect(0.0, 0.0, 10.0, 1.0), {}));
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Pose2 p = pick_free_pose(w, 0.2, seed);
    const double along = std::abs(std::cos(p.theta));
    EXPECT_GT(along, 0.95) << "theta " << p.theta << " at x " << p.x;
  }
}

TEST(GeoPickFreePose, RandomHeadingFromTheSeed) {
  const World w(two_rooms());
  FreePoseConfig c = free_pose_config_defaults();
  c.heading = HeadingChoice::kRandom;
  c.seed = 99;
  const Pose2 a = pick_free_pose(w, c);
  EXPECT_EQ(a.theta, pick_free_pose(w, c).theta);
  EXPECT_GE(a.theta, -std::numbers::pi);
  EXPECT_LT(a.theta, std::numbers::pi);
  c.seed = 100;
  EXPECT_NE(a.theta, pick_free_pose(w, c).theta);
}

TEST(GeoPickFreePose, ThrowsWhenNothingFits) {
  const World w(PolygonWorld(rect(0.0, 0.0, 0.5, 0.5), {}));
  try {
    pick_free_pose(w, 0.3, 1);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no position with clearance 0.300 m"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(pick_free_pose(w, -1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace situated::geometry
