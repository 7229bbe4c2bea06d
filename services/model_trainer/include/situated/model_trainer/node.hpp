#pragma once
// The model_trainer service: /sensory_input -> /model (situated_msgs/Model, transient-local).
// Every accepted sample is appended to <state_dir>/dataset.rec as it arrives; when the dataset
// reaches a size listed in train_at it trains the forward model (section 5.1 protocol) on a
// worker thread, saves <state_dir>/model.ckpt, appends a line to <state_dir>/trials.jsonl and
// publishes the model with a new version. Parameters: docs/services/model_trainer.md.
#include <string>

#include "situated/model_trainer/training.hpp"
#include "situated/rnn/model.hpp"
#include "situated/service/service.hpp"

namespace situated::model_trainer {

struct NodeConfig {
  rnn::Sizes sizes = rnn::sizes_defaults();  // paper: 5 sensory, 4 context, 12 hidden
  ProtocolConfig protocol = default_protocol_config();
  std::string mode = "closed_loop_free_c0";  // closed_loop_free_c0 (paper), warmup_closed_loop, teacher_forced
  std::string train_at = "49,102,193";       // dataset sizes at which to train (paper's Table 1)
  std::string state_dir;                     // dataset.rec, model.ckpt, trials.jsonl ("" : memory only)
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
void validate(NodeConfig& cfg);
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::model_trainer
