// Mean square prediction errors, as the paper reports them: per unit (averaged over the units of
// each vector and over the vectors).
#pragma once

#include "situated/rnn/dataset.hpp"
#include "situated/rnn/model.hpp"

#include <Eigen/Core>

namespace situated::rnn {

// Mean over all elements of (predicted - actual)^2. Throws std::invalid_argument when the shapes
// differ; 0 for empty matrices.
double mse_per_unit(const Eigen::Ref<const Eigen::MatrixXd>& predicted,
                    const Eigen::Ref<const Eigen::MatrixXd>& actual);

// Per column: the mean over rows of (predicted - actual)^2 (e.g. one value per lookahead step).
Eigen::VectorXd mse_per_column(const Eigen::Ref<const Eigen::MatrixXd>& predicted,
                               const Eigen::Ref<const Eigen::MatrixXd>& actual);

// Open-loop one-step prediction error over the whole sequence from context c0: predictions
// p-hat_{n+1} against p_{n+1} for n = skip..N-2 (skip the first predictions while the context
// is still being situated). Throws std::invalid_argument when nothing is left to compare.
double one_step_mse(const ForwardModel& model, const Dataset& data,
                    const Eigen::Ref<const Eigen::VectorXd>& c0, Eigen::Index skip = 0);

// The paper's test of lookahead (section 5.1): situate, then look ahead.
struct LookaheadTrial {
  Rollout entrain;    // open loop over the warmup: p-hat and c for samples start+1..start+warmup-1
  Rollout lookahead;  // closed loop: p-hat and c for samples start+warmup..start+warmup+k-1
  Eigen::MatrixXd actual;  // P x k: the actual p of those lookahead samples
  double mse = 0.0;        // lookahead mean square prediction error per sensory unit
};

// Samples start..start+warmup-1 are fed in as actual inputs (open loop from c_init over the
// first warmup-1, the last one, p_{start+warmup-1}, being the lookahead's p_0), then the model
// looks k = lookahead_steps ahead closed-loop under the recorded motor commands
// x_{start+warmup-1}.. and is compared with the recorded p's. Needs warmup >= 1, lookahead_steps >= 1
// and start + warmup + lookahead_steps <= N; throws std::invalid_argument otherwise.
// Same split of a window as TrainMode::kWarmupClosedLoop.
LookaheadTrial lookahead_trial(const ForwardModel& model, const Dataset& data, Eigen::Index start,
                               int warmup, int lookahead_steps,
                               const Eigen::Ref<const Eigen::VectorXd>& c_init);

}  // namespace situated::rnn
