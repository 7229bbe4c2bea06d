#include "situated/core/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {
// The base's loop: ticks of dt, progress integrated from the commands it gives itself.
situated::MotionProgress run_base(const situated::MotionSetpoint& sp, double dt, int ticks) {
  situated::MotionProgress p;
  for (int k = 0; k < ticks; ++k) {
    const situated::WheelTwist t = situated::track(sp, p, dt);
    p.turned += t.angular * dt;
    p.travelled += std::abs(t.linear) * dt;
  }
  return p;
}
}  // namespace

TEST(Motion, APlainTwistIsHeld) {
  situated::MotionSetpoint sp;
  sp.linear = 0.3;
  sp.angular = 0.2;
  const auto t = situated::track(sp, {0.5, 1.0}, 0.01);
  EXPECT_DOUBLE_EQ(t.linear, 0.3);
  EXPECT_DOUBLE_EQ(t.angular, 0.2);
}

TEST(Motion, TheHeadingTermIsEquationOneCarriedForward) {
  // yaw rate = yaw_gain * (heading - turned): the error decays as exp(-yaw_gain * t).
  situated::MotionSetpoint sp;
  sp.heading = 0.4;
  sp.yaw_gain = 1.0;
  EXPECT_DOUBLE_EQ(situated::initial_twist(sp).angular, 0.4);
  EXPECT_DOUBLE_EQ(situated::track(sp, {0.1, 0.0}, 0.01).angular, 0.3);
  const auto p = run_base(sp, 0.001, 150);  // 0.15 s
  EXPECT_NEAR(0.4 - p.turned, 0.4 * std::exp(-0.15), 1e-4);
  sp.max_yaw_rate = 0.1;
  EXPECT_DOUBLE_EQ(situated::initial_twist(sp).angular, 0.1);
}

TEST(Motion, StopsExactlyAtTheGivenPathAndYaw) {
  situated::MotionSetpoint sp;
  sp.linear = 0.3;
  sp.stop_after = 0.0123;
  auto p = run_base(sp, 0.01, 15);
  EXPECT_NEAR(p.travelled, 0.0123, 1e-12);
  situated::MotionSetpoint turn;
  turn.angular = 1.2;
  turn.yaw_limit = std::numbers::pi;
  p = run_base(turn, 0.01, 300);
  EXPECT_NEAR(p.turned, std::numbers::pi, 1e-12);
  turn.angular = -1.2;
  p = run_base(turn, 0.01, 300);
  EXPECT_NEAR(p.turned, -std::numbers::pi, 1e-12);
  // Backwards too: the path is a length.
  situated::MotionSetpoint back;
  back.linear = -0.1;
  back.stop_after = 0.15;
  p = run_base(back, 0.01, 300);
  EXPECT_NEAR(p.travelled, 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(situated::track(back, p, 0.01).linear, 0.0);
}
