#include "situated/rnn/evaluate.hpp"

#include <stdexcept>
#include <utility>

namespace situated::rnn {

double mse_per_unit(const Eigen::Ref<const Eigen::MatrixXd>& predicted,
                    const Eigen::Ref<const Eigen::MatrixXd>& actual) {
  if (predicted.rows() != actual.rows() || predicted.cols() != actual.cols())
    throw std::invalid_argument("rnn::mse_per_unit: shapes differ");
  if (predicted.size() == 0) return 0.0;
  // mean over units and vectors of (p-hat - p)^2
  return (predicted - actual).squaredNorm() / static_cast<double>(predicted.size());
}

Eigen::VectorXd mse_per_column(const Eigen::Ref<const Eigen::MatrixXd>& predicted,
                               const Eigen::Ref<const Eigen::MatrixXd>& actual) {
  if (predicted.rows() != actual.rows() || predicted.cols() != actual.cols())
    throw std::invalid_argument("rnn::mse_per_column: shapes differ");
  if (predicted.rows() == 0) return Eigen::VectorXd::Zero(predicted.cols());
  // per vector: mean over units of (p-hat - p)^2
  return (predicted - actual).colwise().squaredNorm().transpose() /
         static_cast<double>(predicted.rows());
}

double one_step_mse(const ForwardModel& model, const Dataset& data,
                    const Eigen::Ref<const Eigen::VectorXd>& c0, Eigen::Index skip) {
  validate(data, model.sizes());
  const Eigen::Index n = data.size();
  if (skip < 0 || n - 1 - skip <= 0) throw std::invalid_argument("rnn::one_step_mse: nothing to compare");
  const Rollout r = open_loop(model, data.p.leftCols(n - 1), data.x.head(n - 1), c0);
  // prediction p-hat_{i+1} (column i) against p_{i+1}
  return mse_per_unit(r.p.rightCols(n - 1 - skip), data.p.rightCols(n - 1 - skip));
}

LookaheadTrial lookahead_trial(const ForwardModel& model, const Dataset& data, Eigen::Index start,
                               int warmup, int lookahead_steps,
                               const Eigen::Ref<const Eigen::VectorXd>& c_init) {
  validate(data, model.sizes());
  if (warmup < 1 || lookahead_steps < 1 || start < 0 || start + warmup + lookahead_steps > data.size())
    throw std::invalid_argument("rnn::lookahead_trial: the trial does not fit in the data");
  if (c_init.size() != model.sizes().c) throw std::invalid_argument("rnn::lookahead_trial: c_init must have C units");
  LookaheadTrial trial;
  // open loop over samples start..start+warmup-2: situates the context
  trial.entrain = open_loop(model, data.p.middleCols(start, warmup - 1),
                            data.x.segment(start, warmup - 1), c_init);
  const Eigen::VectorXd c0 = warmup > 1 ? Eigen::VectorXd(trial.entrain.c.col(warmup - 2))
                                        : Eigen::VectorXd(c_init);
  // closed loop from the last actual sample p_{start+warmup-1}
  const Eigen::Index s0 = start + warmup - 1;
  trial.lookahead = lookahead(model, data.p.col(s0), c0, data.x.segment(s0, lookahead_steps));
  trial.actual = data.p.middleCols(s0 + 1, lookahead_steps);
  trial.mse = mse_per_unit(trial.lookahead.p, trial.actual);
  return trial;
}

}  // namespace situated::rnn
