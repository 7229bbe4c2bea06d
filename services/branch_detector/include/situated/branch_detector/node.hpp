#pragma once
// The branch_detector service: /range_profile + /odom -> /cmd_motion (situated_msgs/MotionCommand,
// the set-point the base tracks until the next scan), /cmd_vel (geometry_msgs/Twist, the same
// command held) and /branch_event (situated_msgs/BranchEvent); /goal, /plan and /detector_gate stop
// the robot at events (situated/branch_detector/gate.hpp). Parameters: docs/services/branch_detector.md.
#include "situated/branch_detector/detector.hpp"
#include "situated/service/service.hpp"

namespace situated::branch_detector {

struct NodeConfig {
  DetectorConfig detector;
  uint32_t wait_event_subscribers = 0;  // lock-step: start only once this many readers hear /branch_event
  double odom_wait = 2.0;               // s, lock-step: how long a profile waits for its odometry
  double plan_wait = 5.0;               // s of wall time the robot stops after an event, while a goal is
                                        // active, for the planner's answer (/plan); 0: never stops
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::branch_detector
