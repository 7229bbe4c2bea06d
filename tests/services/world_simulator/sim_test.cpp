#include "situated/world_simulator/sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ws = situated::world_simulator;
namespace geo = situated::geometry;

namespace {
// An empty 10 x 10 m square room, walls at x, y = 0 and 10.
geo::World room() {
  geo::Polygon boundary(2, 4);
  boundary << 0, 10, 10, 0,  //
      0, 0, 10, 10;
  return geo::World(geo::PolygonWorld(boundary, {}));
}
ws::SimConfig quiet() { return ws::default_sim_config(); }
}  // namespace

TEST(Kinematics, StraightLineAtCommandedSpeed) {
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {2.0, 5.0, 0.0});
  ws::set_command(s, 0.3, 0.0);
  for (int k = 0; k < 10; ++k) ws::step(cfg, w, s);
  EXPECT_NEAR(s.pose.x, 2.0 + 0.3 * 1.5, 1e-9);
  EXPECT_NEAR(s.pose.y, 5.0, 1e-9);
  EXPECT_NEAR(s.time, 1.5, 1e-12);
  EXPECT_EQ(s.steps, 10u);
  EXPECT_NEAR(s.path, 0.45, 1e-9);
  // Noise-free odometry equals the true motion, in its own frame.
  EXPECT_NEAR(s.odom.x, 0.45, 1e-9);
}

TEST(Kinematics, ArcOfConstantCurvature) {
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {5.0, 5.0, 0.0});
  // v = 0.3 m/s, w = 0.6 rad/s: a circle of radius 0.5 m; a quarter turn takes pi/2 / 0.6 s.
  ws::set_command(s, 0.3, 0.6);
  auto c = cfg;
  c.range_finder.period = (std::numbers::pi / 2.0) / 0.6 / 20.0;
  c.substep = c.range_finder.period / 4.0;
  for (int k = 0; k < 20; ++k) ws::step(c, w, s);
  EXPECT_NEAR(s.pose.x, 5.5, 1e-9);
  EXPECT_NEAR(s.pose.y, 5.5, 1e-9);
  EXPECT_NEAR(s.pose.theta, std::numbers::pi / 2.0, 1e-9);
}

TEST(Base, TracksAHeadingSetPointBetweenScans) {
  // eq. (1) carried forward: the yaw rate decays with the heading error inside one period,
  // where a held twist would turn at the initial rate the whole period.
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {5.0, 5.0, 0.0});
  situated::MotionSetpoint sp;
  sp.linear = 0.3;
  sp.heading = 0.5;
  sp.yaw_gain = 1.0;
  ws::set_setpoint(s, sp);
  ws::step(cfg, w, s);
  const double held = 0.5 * 0.15;
  EXPECT_LT(s.pose.theta, held);
  EXPECT_NEAR(s.pose.theta, 0.5 * (1.0 - std::exp(-0.15)), 2e-3);  // 10 ms ticks: close to the exponential
  EXPECT_NEAR(s.progress.turned, s.odom.theta, 1e-12);
  // A new set-point restarts the progress.
  ws::set_setpoint(s, sp);
  EXPECT_DOUBLE_EQ(s.progress.turned, 0.0);
}

TEST(Base, StopsAtTheSetPointsPathAndYawWhereverTheScanFalls) {
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {2.0, 5.0, 0.0});
  situated::MotionSetpoint sp;
  sp.linear = 0.3;
  sp.stop_after = 0.0123;  // inside the first period, between two control ticks
  ws::set_setpoint(s, sp);
  ws::step(cfg, w, s);
  ws::step(cfg, w, s);
  EXPECT_NEAR(s.pose.x, 2.0123, 1e-9);
  // A 180 degree turn at 1.2 rad/s ends at pi, not at the next scan.
  situated::MotionSetpoint turn;
  turn.angular = 1.2;
  turn.yaw_limit = std::numbers::pi;
  ws::set_setpoint(s, turn);
  for (int k = 0; k < 20; ++k) ws::step(cfg, w, s);
  EXPECT_NEAR(std::abs(s.pose.theta), std::numbers::pi, 1e-9);
  EXPECT_NEAR(s.pose.x, 2.0123, 1e-9);
}

TEST(Base, ANonFiniteSetPointStopsTheRobot) {
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {2.0, 5.0, 0.0});
  situated::MotionSetpoint sp;
  sp.linear = std::nan("");
  ws::set_setpoint(s, sp);
  ws::step(cfg, w, s);
  EXPECT_DOUBLE_EQ(s.pose.x, 2.0);
}

TEST(Kinematics, WheelSpeedsSaturateKeepingCurvature) {
  auto cfg = quiet();
  cfg.robot.max_wheel_speed = 0.3;
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {5.0, 5.0, 0.0});
  ws::set_command(s, 0.6, 0.0);  // both wheels at 0.6 > 0.3: halved
  ws::step(cfg, w, s);
  EXPECT_NEAR(s.linear, 0.3, 1e-9);
}

TEST(Collision, NeverPassesThroughAWallAndCountsOnsets) {
  const auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {9.0, 5.0, 0.0});
  ws::set_command(s, 0.3, 0.0);
  int reported = 0;
  for (int k = 0; k < 100; ++k) reported += ws::step(cfg, w, s).collided ? 1 : 0;
  EXPECT_LE(s.pose.x, 10.0 - cfg.robot.radius + 1e-9);
  EXPECT_GT(s.pose.x, 10.0 - cfg.robot.radius - 0.01);
  EXPECT_EQ(s.collisions, 1u);  // one continuous collision
  EXPECT_EQ(reported, 1);
  EXPECT_TRUE(s.blocked);
  // Turning away frees it; driving back in is a second collision.
  ws::set_command(s, 0.0, 1.0);
  for (int k = 0; k < 21; ++k) ws::step(cfg, w, s);  // ~pi rad
  ws::set_command(s, 0.3, 0.0);
  ws::step(cfg, w, s);
  EXPECT_FALSE(s.blocked);
  ws::set_command(s, 0.0, 1.0);
  for (int k = 0; k < 21; ++k) ws::step(cfg, w, s);
  ws::set_command(s, 0.3, 0.0);
  for (int k = 0; k < 10; ++k) ws::step(cfg, w, s);
  EXPECT_EQ(s.collisions, 2u);
}

TEST(Collision, TemporaryObstacleBlocks) {
  const auto cfg = quiet();
  geo::World w = room();
  geo::TemporaryObstacle o;
  o.id = 7;
  o.shape = geo::ObstacleShape::kCircle;
  o.centre = geo::Vec2(4.0, 5.0);
  o.radius = 0.3;
  w.add_obstacle(o);
  ws::SimState s = ws::initial_state(cfg, {2.0, 5.0, 0.0});
  ws::set_command(s, 0.3, 0.0);
  for (int k = 0; k < 100; ++k) ws::step(cfg, w, s);
  EXPECT_LE(s.pose.x, 4.0 - 0.3 - cfg.robot.radius + 1e-9);
  EXPECT_EQ(s.collisions, 1u);
}

TEST(RangeFinder, PapersGeometryAndRep117) {
  auto cfg = quiet();
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {5.0, 5.0, 0.0});  // facing +x: wall at 5 m
  const auto r = ws::scan(cfg, w, s);
  ASSERT_EQ(r.size(), 24u);
  EXPECT_NEAR(ws::beam_angle(cfg.range_finder, 0), -80.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(ws::beam_angle(cfg.range_finder, 23), 80.0 * std::numbers::pi / 180.0, 1e-12);
  // Beam at angle a hits x = 10 at 5 / cos(a) (> 5 m: no return), or the side walls.
  for (int i = 0; i < 24; ++i) {
    const double a = ws::beam_angle(cfg.range_finder, i);
    const double expect = std::min(5.0 / std::cos(a), 5.0 / std::abs(std::sin(a)));
    if (expect > 5.0 + 1e-9) EXPECT_TRUE(std::isinf(r[static_cast<size_t>(i)]) && r[static_cast<size_t>(i)] > 0) << i;
    else EXPECT_NEAR(r[static_cast<size_t>(i)], expect, 1e-4) << i;
  }
  // Too close: -inf.
  ws::SimState near = ws::initial_state(cfg, {9.9, 5.0, 0.0});
  const auto rn = ws::scan(cfg, w, near);
  EXPECT_TRUE(std::isinf(rn[12]) && rn[12] < 0);
}

TEST(RangeFinder, SeededNoiseIsReproducibleAndDropoutsAreNaN) {
  auto cfg = quiet();
  cfg.range_finder.noise_sigma = 0.02;
  cfg.range_finder.noise_proportional = 0.01;
  cfg.range_finder.dropout_probability = 0.2;
  cfg.seed = 42;
  const geo::World w = room();
  ws::SimState a = ws::initial_state(cfg, {3.0, 3.0, 0.5});
  ws::SimState b = ws::initial_state(cfg, {3.0, 3.0, 0.5});
  int nans = 0;
  double dev = 0.0;
  int finite = 0;
  auto clean = quiet();
  ws::SimState c = ws::initial_state(clean, {3.0, 3.0, 0.5});
  const auto truth = ws::scan(clean, w, c);
  for (int k = 0; k < 50; ++k) {
    const auto ra = ws::scan(cfg, w, a);
    const auto rb = ws::scan(cfg, w, b);
    for (size_t i = 0; i < ra.size(); ++i) {
      if (std::isnan(ra[i])) {
        ++nans;
        EXPECT_TRUE(std::isnan(rb[i]));
        continue;
      }
      EXPECT_EQ(ra[i], rb[i]);
      if (std::isfinite(ra[i]) && std::isfinite(truth[i])) {
        dev += std::abs(ra[i] - truth[i]);
        ++finite;
      }
    }
  }
  EXPECT_NEAR(nans / (50.0 * 24.0), 0.2, 0.05);
  ASSERT_GT(finite, 100);
  EXPECT_GT(dev / finite, 0.01);  // noise is there
  EXPECT_LT(dev / finite, 0.2);   // and of the configured size
}

TEST(Slip, OdometryDriftsOnlyWithSlip) {
  auto cfg = quiet();
  cfg.slip_sigma = 0.05;
  cfg.seed = 3;
  const geo::World w = room();
  ws::SimState s = ws::initial_state(cfg, {2.0, 5.0, 0.0});
  ws::set_command(s, 0.3, 0.0);
  for (int k = 0; k < 30; ++k) ws::step(cfg, w, s);
  EXPECT_NEAR(s.pose.x - 2.0, 0.3 * 4.5, 1e-9);  // the true motion is unaffected
  EXPECT_GT(std::abs(s.odom.x - 1.35) + std::abs(s.odom.y), 1e-4);
}

TEST(Validate, NamesTheField) {
  auto cfg = quiet();
  cfg.range_finder.period = 0.0;
  try {
    ws::validate(cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("range_finder.period"), std::string::npos);
  }
}
