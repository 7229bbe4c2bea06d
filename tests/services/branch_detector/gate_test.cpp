#include "situated/branch_detector/gate.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace situated::branch_detector {
namespace {

TEST(EventGate, WithoutGoalOrGateTheRobotNeverStops) {
  EventGate g(5.0);
  EXPECT_FALSE(g.on_event(0, 0.0));
  EXPECT_FALSE(g.check(0.1).hold);
  EXPECT_FALSE(g.holding());
}

TEST(EventGate, AnActiveGoalStopsAtEachEventUntilItsPlanOrTheTimeout) {
  EventGate g(5.0);
  g.on_goal(7, true);
  EXPECT_TRUE(g.on_event(3, 10.0));
  EXPECT_TRUE(g.holding());
  g.on_plan(2);  // another event's answer
  EXPECT_TRUE(g.check(11.0).hold);
  g.on_plan(3);
  EXPECT_FALSE(g.check(11.0).hold);

  EXPECT_TRUE(g.on_event(4, 20.0));
  EventGate::Check c = g.check(24.9);
  EXPECT_TRUE(c.hold);
  EXPECT_FALSE(c.plan_timed_out);
  c = g.check(25.1);
  EXPECT_FALSE(c.hold);
  EXPECT_TRUE(c.plan_timed_out);
  EXPECT_FALSE(g.check(25.2).plan_timed_out);  // reported once

  EXPECT_TRUE(g.on_event(5, 30.0));
  g.on_goal(7, false);  // cancelled: no wait
  EXPECT_FALSE(g.check(30.1).hold);
  EXPECT_FALSE(g.on_event(6, 31.0));
}

TEST(EventGate, PlanWaitZeroNeverStopsForAPlan) {
  EventGate g(0.0);
  g.on_goal(1, true);
  EXPECT_FALSE(g.on_event(0, 0.0));
  EXPECT_FALSE(g.holding());
  EXPECT_THROW(EventGate(-1.0), std::invalid_argument);
}

TEST(EventGate, TheGateHoldsAfterEveryEventBeyondItsRelease) {
  EventGate g(5.0);
  g.on_gate(true, 10, 0);
  for (uint32_t s = 0; s <= 10; ++s) {
    g.on_event(s, 0.0);
    EXPECT_FALSE(g.check(1000.0).hold) << s;
  }
  g.on_event(11, 0.0);
  EXPECT_TRUE(g.gated());
  EXPECT_TRUE(g.check(1000.0).hold);  // no timeout: the holder decides
  g.on_gate(true, 10, 0);             // a release short of the event changes nothing
  EXPECT_TRUE(g.check(1000.0).hold);
  g.on_gate(true, 11, 0);
  EXPECT_FALSE(g.check(1000.0).hold);
  g.on_event(12, 0.0);
  EXPECT_TRUE(g.check(0.0).hold);
  g.on_gate(false, 0, 0);  // disabled: free
  EXPECT_FALSE(g.check(0.0).hold);
  g.on_event(13, 0.0);
  EXPECT_FALSE(g.check(0.0).hold);
}

TEST(EventGate, AGateEnabledBeforeAnyReleaseHoldsAtTheNextEvent) {
  EventGate g(5.0);
  g.on_event(0, 0.0);
  g.on_event(1, 0.0);
  g.on_gate(true, 1, 0);
  EXPECT_FALSE(g.check(0.0).hold);  // events already passed are not waited at
  g.on_event(2, 0.0);
  EXPECT_TRUE(g.check(0.0).hold);
}

TEST(EventGate, AReleaseForAGoalWaitsForThatGoalInEitherOrder) {
  // Release first, goal second.
  EventGate a(5.0);
  a.on_gate(true, 4, 0);
  a.on_event(5, 0.0);
  a.on_gate(true, 5, 9);
  EXPECT_TRUE(a.check(0.0).hold);  // goal 9 not here yet
  a.on_goal(8, true);
  EXPECT_TRUE(a.check(0.0).hold);  // another goal
  a.on_goal(9, true);
  EXPECT_FALSE(a.check(0.0).hold);
  EXPECT_TRUE(a.on_event(6, 0.0));  // the next event awaits goal 9's plan
  // Goal first, release second: the same.
  EventGate b(5.0);
  b.on_gate(true, 4, 0);
  b.on_event(5, 0.0);
  b.on_goal(9, true);
  b.on_gate(true, 5, 9);
  EXPECT_FALSE(b.check(0.0).hold);
  EXPECT_TRUE(b.on_event(6, 0.0));
}

TEST(EventGate, AReleaseForNoGoalWaitsForTheCancel) {
  EventGate g(5.0);
  g.on_goal(3, true);
  g.on_gate(true, 7, 3);
  g.on_event(8, 0.0);
  g.on_plan(8);
  EXPECT_TRUE(g.check(0.0).hold);
  g.on_gate(true, 10, 0);  // go on without a goal: not while goal 3 is active
  EXPECT_TRUE(g.check(0.0).hold);
  g.on_goal(3, false);
  EXPECT_FALSE(g.check(0.0).hold);
  EXPECT_FALSE(g.on_event(9, 0.0));
  EXPECT_FALSE(g.check(0.0).hold);
}

TEST(EventGate, BothWaitsMustEndBeforeTheRobotGoesOn) {
  EventGate g(5.0);
  g.on_goal(2, true);
  g.on_gate(true, 3, 2);
  EXPECT_TRUE(g.on_event(4, 0.0));
  g.on_gate(true, 4, 2);  // released by the gate, the plan still missing
  EXPECT_TRUE(g.check(1.0).hold);
  g.on_plan(4);
  EXPECT_FALSE(g.check(1.0).hold);
  EXPECT_TRUE(g.on_event(5, 2.0));
  g.on_plan(5);  // answered, the gate still holding
  EXPECT_TRUE(g.check(3.0).hold);
  EXPECT_TRUE(g.gated());
}

}  // namespace
}  // namespace situated::branch_detector
