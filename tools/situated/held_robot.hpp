#pragma once
// The robot held at events through /detector_gate, so that an experiment acts at events named
// by the seed and not at whichever event a message happens to reach the robot: in lock-step
// the robot is far faster than any reaction.
#include <cstdint>
#include <optional>

#include "learn_session.hpp"
#include "true_poses.hpp"
#include "situated/dds/dds.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

// A /detector_gate command: the robot stops after every event beyond `through` while `enabled`;
// the release takes effect once goal `goal_id` is the active one (0: once none is).
void write_gate(dds::Writer<msgs::DetectorGate>& out, bool enabled, uint32_t through, uint32_t goal_id);

// Holds the robot at the event after `through` and lets it go on when asked; disables the gate
// when destroyed.
class HeldRobot {
 public:
  HeldRobot(learn::Observer& obs, ServiceSet& services, TruePoses& truth, dds::Writer<msgs::DetectorGate>& out,
            uint32_t through)
      : obs_(obs), services_(services), truth_(truth), out_(out), through_(through) {}
  ~HeldRobot();
  HeldRobot(const HeldRobot&) = delete;
  HeldRobot& operator=(const HeldRobot&) = delete;

  // The event the robot is held at, once its true pose, its sensory input and its situation are
  // in (what an experiment decides there is then the same in every run).
  uint32_t held();
  // The robot at an event beyond the release, if it is there yet.
  std::optional<uint32_t> waiting_at() const;
  // Let it go through `events` more events (it is then held at the `events`-th), once goal
  // `goal_id` is active at the detector (0: once none is).
  void go_on(uint32_t events, uint32_t goal_id = 0);

 private:
  learn::Observer& obs_;
  ServiceSet& services_;
  TruePoses& truth_;
  dds::Writer<msgs::DetectorGate>& out_;
  uint32_t through_;
};

}  // namespace situated::tools
