#include "situated/model_trainer/training.hpp"

#include <stdexcept>

namespace situated::model_trainer {

ProtocolConfig default_protocol_config() { return ProtocolConfig{}; }

ProtocolResult train_protocol(const rnn::Dataset& data, const rnn::Sizes& sizes, const ProtocolConfig& cfg,
                              const std::function<void(int run, int iteration, double loss)>& progress) {
  if (cfg.max_runs < 1) throw std::invalid_argument("max_runs must be >= 1");
  if (!(cfg.target_mse > 0.0)) throw std::invalid_argument("target_mse must be > 0");
  ProtocolResult out{rnn::train(data, sizes, cfg.train,
                                [&](int it, double loss) {
                                  if (progress) progress(0, it, loss);
                                }),
                     1, 0, 0.0, false};
  out.total_iterations = out.best.iterations;
  out.seconds = out.best.seconds;
  // Section 5.1: repeated from fresh random weights while the error per output unit stays
  // above the target.
  for (int run = 1; out.best.mse_per_output_unit > cfg.target_mse && run < cfg.max_runs; ++run) {
    rnn::TrainConfig c = cfg.train;
    c.seed = cfg.train.seed + static_cast<uint64_t>(run);
    rnn::TrainResult r = rnn::train(data, sizes, c, [&](int it, double loss) {
      if (progress) progress(run, it, loss);
    });
    ++out.runs;
    out.total_iterations += r.iterations;
    out.seconds += r.seconds;
    if (r.mse_per_output_unit < out.best.mse_per_output_unit) out.best = std::move(r);
  }
  out.converged = out.best.mse_per_output_unit <= cfg.target_mse;
  return out;
}

}  // namespace situated::model_trainer
