#include "situated/geometry/rasterize.hpp"
#include "situated/geometry/world.hpp"

#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace situated::geometry {
namespace {

using test::rect;
constexpr double kPi = std::numbers::pi;

TemporaryObstacle circle(std::uint32_t id, double x, double y, double r) {
  TemporaryObstacle o;
  o.id = id;
  o.shape = ObstacleShape::kCircle;
  o.centre = Vec2(x, y);
  o.radius = r;
  return o;
}

TemporaryObstacle box(std::uint32_t id, double x, double y, double sx, double sy, double yaw) {
  TemporaryObstacle o;
  o.id = id;
  o.shape = ObstacleShape::kBox;
  o.centre = Vec2(x, y);
  o.size_x = sx;
  o.size_y = sy;
  o.yaw = yaw;
  return o;
}

// The same room as a polygon world and as a grid (0.01 m), so every check runs on both kinds.
std::vector<World> both_kinds() {
  const PolygonWorld pw(rect(0.0, 0.0, 6.0, 4.0), {});
  std::vector<World> worlds;
  worlds.emplace_back(pw);
  worlds.push_back(World::from_grid(rasterize(pw, 0.01, 0.0)));
  return worlds;
}

TEST(GeoTemporaryObstacles, CircleBlocksRaysAndIsRemovable) {
  for (World& w : both_kinds()) {
    const double tol = w.is_grid() ? 0.011 : 1e-12;
    const Vec2 o(1.0, 2.0);
    EXPECT_NEAR(w.raycast(o, 0.0, 10.0), 5.0, tol);
    w.add_obstacle(circle(7, 3.0, 2.0, 0.5));
    EXPECT_NEAR(w.raycast(o, 0.0, 10.0), 1.5, 1e-12);
    // Off-centre chord: the ray at y = 2.3 meets the circle at x = 3 - sqrt(0.25 - 0.09) = 2.6.
    EXPECT_NEAR(w.raycast(Vec2(1.0, 2.3), 0.0, 10.0), 1.6, 1e-12);
    // Missing it above.
    EXPECT_NEAR(w.raycast(Vec2(1.0, 2.6), 0.0, 10.0), 5.0, tol);
    // From inside the circle: 0.
    EXPECT_DOUBLE_EQ(w.raycast(Vec2(3.1, 2.0), kPi, 10.0), 0.0);
    // Beyond max range: no hit.
    EXPECT_FALSE(w.raycast_hit(o, 0.0, 1.0).hit);
    EXPECT_EQ(w.obstacles().size(), 1u);
    EXPECT_TRUE(w.remove_obstacle(7));
    EXPECT_FALSE(w.remove_obstacle(7));
    EXPECT_NEAR(w.raycast(o, 0.0, 10.0), 5.0, tol);
  }
}

TEST(GeoTemporaryObstacles, OrientedBox) {
  for (World& w : both_kinds()) {
    // A 1 x 1 m box turned 45 degrees: its left corner is at x = 3 - sqrt(0.5).
    w.add_obstacle(box(1, 3.0, 2.0, 1.0, 1.0, kPi / 4));
    EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0), 2.0 - std::sqrt(0.5), 1e-12);
    // Straight down onto its top corner at y = 2 + sqrt(0.5).
    EXPECT_NEAR(w.raycast(Vec2(3.0, 3.9), -kPi / 2, 10.0), 1.9 - std::sqrt(0.5), 1e-12);
    // A face: from (4, 3) toward the box centre, the face is 0.5 m from the centre.
    const Vec2 o(3.0 + 1.0 * std::cos(kPi / 4), 2.0 + 1.0 * std::sin(kPi / 4));
    EXPECT_NEAR(w.raycast(o, kPi + kPi / 4, 10.0), 0.5, 1e-12);
    EXPECT_TRUE(w.is_solid(Vec2(3.0, 2.6)));
    EXPECT_FALSE(w.is_solid(Vec2(3.45, 2.45)));  // outside the diamond's edge
    EXPECT_DOUBLE_EQ(w.raycast(Vec2(3.0, 2.0), 0.0, 10.0), 0.0);
  }
}

TEST(GeoTemporaryObstacles, ReplaceByIdAndClear) {
  World w(PolygonWorld(rect(0.0, 0.0, 6.0, 4.0), {}));
  w.add_obstacle(circle(3, 3.0, 2.0, 0.5));
  w.add_obstacle(circle(3, 4.0, 2.0, 0.5));  // same id: moved
  ASSERT_EQ(w.obstacles().size(), 1u);
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0), 2.5, 1e-12);
  w.add_obstacle(box(4, 2.0, 2.0, 0.2, 0.2, 0.0));
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0), 0.9, 1e-12);
  w.clear_obstacles();
  EXPECT_TRUE(w.obstacles().empty());
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0), 5.0, 1e-12);
}

TEST(GeoTemporaryObstacles, WallInFrontOfObstacleStillWins) {
  World w(PolygonWorld(rect(0.0, 0.0, 6.0, 4.0), {rect(2.0, 1.0, 2.5, 3.0)}));
  w.add_obstacle(circle(1, 4.0, 2.0, 0.5));
  EXPECT_NEAR(w.raycast(Vec2(1.0, 2.0), 0.0, 10.0), 1.0, 1e-12);
}

TEST(GeoTemporaryObstacles, BadSizesAreRejected) {
  World w(PolygonWorld(rect(0.0, 0.0, 6.0, 4.0), {}));
  EXPECT_THROW(w.add_obstacle(circle(1, 1.0, 1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(w.add_obstacle(circle(1, std::nan(""), 1.0, 0.3)), std::invalid_argument);
  EXPECT_THROW(w.add_obstacle(box(1, 1.0, 1.0, 0.3, -1.0, 0.0)), std::invalid_argument);
  EXPECT_TRUE(w.obstacles().empty());
}

}  // namespace
}  // namespace situated::geometry
