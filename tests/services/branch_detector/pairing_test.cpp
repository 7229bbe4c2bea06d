// Tests of branch_detector::Pairing: a profile goes with the odometry of its stamp; in lock-step
// it waits odom_wait for it and then goes with the latest; in real time it goes with the latest
// at once; profiles leave in order.
#include "situated/branch_detector/pairing.hpp"

#include <gtest/gtest.h>

namespace situated::branch_detector {
namespace {

PendingProfile profile_at(double stamp) {
  PendingProfile p;
  p.stamp = stamp;
  p.profile = {1.0f, 2.0f};
  p.ranges = p.profile;
  return p;
}

Odometry odom_x(double x) { return Odometry{x, 0.0, 0.0, 0.3}; }

TEST(Pairing, AProfileGoesWithTheOdometryOfItsStamp) {
  Pairing pairing(PairingConfig{true, 2.0});
  pairing.add_odom(0.15, odom_x(1.0));
  pairing.add_odom(0.30, odom_x(2.0));
  pairing.add_odom(0.45, odom_x(3.0));
  pairing.add_profile(profile_at(0.30), 10.0);
  const std::vector<Paired> out = pairing.ready(10.0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].exact);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 2.0);
  EXPECT_DOUBLE_EQ(out[0].profile.stamp, 0.30);
  EXPECT_EQ(pairing.pending(), 0u);
}

TEST(Pairing, InLockStepAProfileWaitsForItsOdometryThenGoesWithTheLatest) {
  Pairing pairing(PairingConfig{true, 2.0});
  pairing.add_odom(0.15, odom_x(1.0));
  pairing.add_profile(profile_at(0.30), 10.0);
  EXPECT_TRUE(pairing.ready(11.0).empty());
  EXPECT_EQ(pairing.pending(), 1u);
  const std::vector<Paired> out = pairing.ready(12.5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].exact);
  EXPECT_DOUBLE_EQ(out[0].waited, 2.5);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 1.0);
}

TEST(Pairing, InLockStepTheOdometryThatArrivesLateStillPairs) {
  Pairing pairing(PairingConfig{true, 2.0});
  pairing.add_profile(profile_at(0.30), 10.0);
  EXPECT_TRUE(pairing.ready(10.5).empty());
  pairing.add_odom(0.30, odom_x(7.0));
  const std::vector<Paired> out = pairing.ready(10.6);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].exact);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 7.0);
}

TEST(Pairing, InRealTimeAProfileGoesWithTheLatestOnceThereIsAny) {
  Pairing pairing(PairingConfig{false, 2.0});
  pairing.add_profile(profile_at(0.30), 10.0);
  EXPECT_TRUE(pairing.ready(10.0).empty());  // nothing to go by yet
  pairing.add_odom(0.21, odom_x(4.0));
  const std::vector<Paired> out = pairing.ready(10.01);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].exact);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 4.0);
}

TEST(Pairing, ProfilesLeaveInTheOrderTheyCameAndAWaitingOneHoldsTheRest) {
  Pairing pairing(PairingConfig{true, 2.0});
  pairing.add_odom(0.15, odom_x(1.0));
  pairing.add_profile(profile_at(0.15), 10.0);
  pairing.add_profile(profile_at(0.30), 10.0);
  pairing.add_profile(profile_at(0.45), 10.0);
  pairing.add_odom(0.45, odom_x(3.0));
  std::vector<Paired> out = pairing.ready(10.1);
  ASSERT_EQ(out.size(), 1u);  // 0.30 has no odometry yet and holds 0.45 behind it
  EXPECT_DOUBLE_EQ(out[0].profile.stamp, 0.15);
  pairing.add_odom(0.30, odom_x(2.0));
  out = pairing.ready(10.2);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 2.0);
  EXPECT_DOUBLE_EQ(out[1].odom.x, 3.0);
}

TEST(Pairing, KeepsABoundedOdometryHistory) {
  PairingConfig cfg{true, 2.0};
  cfg.odom_history = 4;
  Pairing pairing(cfg);
  for (int i = 0; i < 10; ++i) pairing.add_odom(0.15 * i, odom_x(i));
  pairing.add_profile(profile_at(0.15), 10.0);  // its odometry has been forgotten
  EXPECT_TRUE(pairing.ready(10.0).empty());
  pairing.add_profile(profile_at(0.15 * 9), 10.0);
  const std::vector<Paired> out = pairing.ready(13.0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].exact);
  EXPECT_DOUBLE_EQ(out[0].odom.x, 9.0);  // the latest
  EXPECT_TRUE(out[1].exact);
}

}  // namespace
}  // namespace situated::branch_detector
