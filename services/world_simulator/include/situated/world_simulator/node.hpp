#pragma once
// The world_simulator service: a workspace, the simulated YAMABICO and its range finder.
// Subscribes /cmd_motion (a set-point its base tracks every substep) or /cmd_vel, and /obstacles; publishes /scan, /odom, /ground_truth (evaluation only)
// and /collision. Parameters: docs/services/world_simulator.md.
#include <cstdint>
#include <string>

#include "situated/service/service.hpp"
#include "situated/world_simulator/sim.hpp"

namespace situated::world_simulator {

struct NodeConfig {
  SimConfig sim;
  std::string workspace = "paper-room";  // name under deploy/workspaces/ or a path (.yaml map_server, .txtpb polygon)
  std::string start;                     // "x,y,theta" (m, m, rad); empty: the workspace's own, else picked from the seed
  double start_clearance = 0.5;          // m, clearance of a picked start pose
  double max_sim_time = 0.0;             // s, stop after this much simulated time (0: run until stopped)
  double step_timeout = 5.0;             // s, lock-step: warn when a command takes longer than this
  double resend_after = 0.5;             // s, lock-step: send the same scan again when no command came
  uint32_t wait_truth_subscribers = 0;   // lock-step: send the first scan only once this many readers hear /ground_truth
  std::string summary_file;              // JSON written at exit: steps, collisions, path, times
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
int run(service::Context& ctx, const NodeConfig& cfg);

// "x,y,theta" -> pose; throws std::invalid_argument naming the text.
geometry::Pose2 parse_pose(const std::string& text);

}  // namespace situated::world_simulator
