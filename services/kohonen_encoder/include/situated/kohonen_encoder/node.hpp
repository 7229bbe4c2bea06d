#pragma once
// The kohonen_encoder service: /branch_event -> /sensory_input (situated_msgs/SensoryInput), and
// the codebook on /codebook (transient-local). It keeps every profile it accepts; once
// train_after profiles are in it trains the Kohonen map off-line (section 3), saves and
// publishes the codebook, and encodes every event so far and from then on.
// Parameters: docs/services/kohonen_encoder.md.
#include <string>

#include "situated/kohonen_encoder/encoding.hpp"
#include "situated/service/service.hpp"
#include "situated/som/train.hpp"

namespace situated::kohonen_encoder {

struct NodeConfig {
  som::LatticeShape lattice = som::lattice_shape_defaults();  // paper: l = 3, m = 6
  som::TrainConfig train = som::train_config_defaults();
  std::string rule = "online";        // online or batch
  std::string init = "pca";           // pca or random
  std::string metric = "euclidean";   // euclidean or manhattan: the winner search in training and encoding
  EncodingConfig encoding;
  uint32_t train_after = 100;         // profiles collected before the map is trained
  std::string state_dir;              // keeps profiles.rec and codebook.bin here ("" : memory only)
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
void validate(NodeConfig& cfg);  // also turns rule/init/metric text into the enums
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::kohonen_encoder
