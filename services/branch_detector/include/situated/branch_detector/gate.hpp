#pragma once
// When the robot stops at an event and when it goes on, apart from DDS:
//  - planning (section 5.2: "the robot was stopped at the branch A ... Then the robot performed
//    its planning"): while a goal is active the robot stops after each event until the planner
//    answers that event, or plan_wait passes;
//  - a gate (beyond the paper, for experiments that must be repeatable): while it is enabled the
//    robot stops after every event beyond the one it was released through, however long the
//    one who holds it takes. A release names the goal it expects (0: none): it takes effect once
//    that goal is active here (or, for 0, none is), so whether the next event awaits a plan does
//    not depend on the order in which the release and the goal arrive.
// The robot stops at the event's own scan, so what it does next does not depend on how long it
// waited. No DDS, no logging; times are seconds of a steady clock.
#include <cstdint>
#include <optional>

namespace situated::branch_detector {

class EventGate {
 public:
  explicit EventGate(double plan_wait);  // s; 0: never stop for a plan

  void on_goal(uint32_t id, bool active);
  // A gate command: enabled, and released through event `through` once goal `goal_id` is the
  // active one (0: once no goal is).
  void on_gate(bool enabled, uint32_t through, uint32_t goal_id);
  void on_plan(uint32_t situation_seq);
  // The detector made event `seq` at time `now`: whether it awaits the planner's answer.
  bool on_event(uint32_t seq, double now);

  struct Check {
    bool hold = false;            // the robot stays stopped at its last event
    bool plan_timed_out = false;  // the wait for a plan ended without one (at most once per event)
  };
  // At a scan, before the detector steps.
  Check check(double now);
  bool holding() const { return awaiting_.has_value() || gated(); }
  bool gated() const { return held_at_.has_value(); }  // held by the gate at its last event

 private:
  struct Release {
    uint32_t through, goal_id;
  };
  void release(const Release& r);
  bool expected(uint32_t goal_id) const;

  double plan_wait_;
  bool goal_active_ = false;
  uint32_t goal_id_ = 0;
  std::optional<uint32_t> awaiting_;
  double deadline_ = 0.0;
  bool enabled_ = false;
  std::optional<uint32_t> through_;      // released through this event (none: not yet)
  std::optional<uint32_t> held_at_;      // the event the gate holds the robot at
  std::optional<Release> pending_;       // a release for a goal not yet active here
};

}  // namespace situated::branch_detector
