#pragma once
// The training protocol of section 5.1: runs of `iterations` from fresh random weights,
// repeated while the mean square learning error per output unit stays above the target
// (paper: 20,000 iterations, 0.01). Pure math over situated_rnn.
#include <functional>

#include "situated/rnn/train.hpp"

namespace situated::model_trainer {

struct ProtocolConfig {
  rnn::TrainConfig train = rnn::train_config_defaults();
  double target_mse = 0.01;   // per output unit (paper: 0.01)
  int max_runs = 5;           // runs from fresh random weights before giving up (the best is kept)
};
ProtocolConfig default_protocol_config();

struct ProtocolResult {
  rnn::TrainResult best;      // the accepted run (the first below the target, else the best)
  int runs = 0;               // runs made (restarts = runs - 1)
  long total_iterations = 0;  // over all runs
  double seconds = 0.0;
  bool converged = false;     // best.mse_per_output_unit <= target_mse
};

// Run r uses seed train.seed + r, so a protocol is reproducible from its seed.
ProtocolResult train_protocol(const rnn::Dataset& data, const rnn::Sizes& sizes, const ProtocolConfig& cfg,
                              const std::function<void(int run, int iteration, double loss)>& progress = {});

}  // namespace situated::model_trainer
