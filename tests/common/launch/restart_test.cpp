#include "situated/launch/restart.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace l = situated::launch;

TEST(RestartTracker, BackoffDoublesUpToTheCapThenGivesUp) {
  l::RestartPolicy p;
  p.initial_backoff = 1.0;
  p.factor = 2.0;
  p.max_backoff = 3.0;
  p.stable_after = 60.0;
  p.max_restarts = 4;
  l::RestartTracker t(p);
  t.started(0.0);
  EXPECT_DOUBLE_EQ(t.died(5.0), 6.0);    // 1 s
  t.started(6.0);
  EXPECT_DOUBLE_EQ(t.died(7.0), 9.0);    // 2 s
  t.started(9.0);
  EXPECT_DOUBLE_EQ(t.died(10.0), 13.0);  // 4 s, capped at 3 s
  t.started(13.0);
  EXPECT_DOUBLE_EQ(t.died(14.0), 17.0);  // still 3 s
  EXPECT_EQ(t.restarts_in_a_row(), 4);
  t.started(17.0);
  EXPECT_LT(t.died(18.0), 0.0);          // the fifth death in a row: give up
  EXPECT_EQ(t.restarts(), 4);
}

TEST(RestartTracker, AStableRunResetsTheBackoff) {
  l::RestartPolicy p;
  p.initial_backoff = 0.5;
  p.stable_after = 10.0;
  p.max_restarts = 2;
  l::RestartTracker t(p);
  t.started(0.0);
  EXPECT_DOUBLE_EQ(t.died(1.0), 1.5);
  t.started(1.5);
  EXPECT_DOUBLE_EQ(t.died(2.0), 3.0);    // 1 s
  t.started(3.0);
  EXPECT_DOUBLE_EQ(t.died(20.0), 20.5);  // ran 17 s > stable_after: 0.5 s again, budget renewed
  EXPECT_EQ(t.restarts_in_a_row(), 1);
  EXPECT_EQ(t.restarts(), 3);
}

TEST(RestartTracker, ZeroRestartsNeverRestartsAndBadPoliciesNameTheField) {
  l::RestartPolicy p;
  p.max_restarts = 0;
  l::RestartTracker t(p);
  t.started(0.0);
  EXPECT_LT(t.died(100.0), 0.0);
  p.max_restarts = 1;
  p.factor = 0.5;
  try {
    l::validate(p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restart.factor"), std::string::npos) << e.what();
  }
  p.factor = 2.0;
  p.hang_after = -1.0;
  try {
    l::validate(p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restart.hang_after"), std::string::npos) << e.what();
  }
}
