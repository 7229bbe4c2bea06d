#pragma once
// The situator service: /model + /sensory_input -> /situation. Follows the robot in open-loop
// mode with the latest model; publishes, for every sensory input, whether the robot is
// situated, the context, the prediction it made and its error. A new model version restarts it
// from a random context. A /situator_command RESET starts an episode at a named input, replayed
// from the inputs kept when the robot has passed it. Parameters: docs/services/situator.md.
#include "situated/service/service.hpp"
#include "situated/situator/episodes.hpp"
#include "situated/situator/situator.hpp"

namespace situated::situator {

struct NodeConfig {
  SituatorConfig situator;
  EpisodesConfig episodes;
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::situator
