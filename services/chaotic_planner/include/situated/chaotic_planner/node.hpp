#pragma once
// The chaotic_planner service: /model + /situation + /goal -> /plan (situated_msgs/Plan,
// latched). While a goal is active it answers every branch event: a new motor program from the
// situated state (chaotic steepest descent by default), "continue", "none" (not situated) or
// "done". Parameters: docs/services/chaotic_planner.md.
#include "situated/chaotic_planner/planner.hpp"
#include "situated/service/service.hpp"

namespace situated::chaotic_planner {

struct NodeConfig {
  PlannerConfig planner = default_planner_config();
  std::string search = "csd";             // csd, sd, random, annealing, exhaustive
  std::string distance = "squared";       // E_c: squared (paper) or linear
  std::string tau_rule = "goal_distance"; // goal_distance, or full (the paper: with mu E_m)
  std::string motor_input = "clip";       // clip, squash, raw (the paper)
  std::string past_tau = "binarise";      // binarise, freeze, none (the paper)
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
void validate(NodeConfig& cfg);  // also turns the text options into the enums
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::chaotic_planner
