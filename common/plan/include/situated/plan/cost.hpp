// The cost of a motor program, eq. (4), through the forward model in closed-loop mode (section
// 4.2): from the situated state (p_0, c_0) the model is unrolled into a cascade of tau_max steps
// driven by the motor units x_0..x_{tau_max-1}; for each tau = 1..tau_max
//   E(tau) = eps E_g + gamma E_c + mu E_m,
//   E_g = 1/2 (p_d - p-hat_tau)^T (p_d - p-hat_tau),
//   E_c = 1/2 sum_{n=1}^{tau} (p-hat^l_n)^2        (DistanceCost::kLinear: sum_n p-hat^l_n),
//   E_m = -sum_{n=0}^{tau-1} int_0^{x_n} [phi((x - 0.5)/T) - x] dx,
// tau is the step of least cost (TauRule), and dE/dx_n (n < tau) is back-propagated through the
// cascade (eq. 5). A CostFunction owns its buffers: forward() and gradient() allocate nothing.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/types.hpp"
#include "situated/rnn/model.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>

namespace situated::plan {

namespace detail {
class CostCore;
}

// dE_g/dx_n, dE_c/dx_n and dE_m/dx_n separately, unweighted; 0 for n >= tau.
struct TermGradients {
  Eigen::VectorXd goal;          // tau_max
  Eigen::VectorXd distance;      // tau_max
  Eigen::VectorXd binarisation;  // tau_max
};

class CostFunction {
 public:
  // Throws std::invalid_argument naming the field for a bad config (validate(CostConfig)), a
  // problem that does not fit the model (validate(Problem, Sizes)), or distance_unit >= P.
  CostFunction(const rnn::ForwardModel& model, const Problem& problem, const CostConfig& config);
  ~CostFunction();
  CostFunction(CostFunction&&) noexcept;
  CostFunction& operator=(CostFunction&&) noexcept;
  CostFunction(const CostFunction&) = delete;
  CostFunction& operator=(const CostFunction&) = delete;

  const rnn::ForwardModel& model() const { return model_; }
  const Problem& problem() const { return problem_; }
  const CostConfig& config() const { return config_; }
  int tau_max() const { return config_.tau_max; }

  // The cascade at x (tau_max motor units, any real values): predictions and the criterion for
  // every tau. Returns the tau (1..tau_max) of least criterion, the smallest on ties. Throws
  // std::invalid_argument for a wrong size or a non-finite x.
  int forward(const Eigen::Ref<const Eigen::VectorXd>& x);
  // After forward(): P x tau_max, column n is p-hat_{n+1}. Valid until the next call.
  Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> predicted() const;
  // After forward(): tau_max entries, entry tau - 1 the value the tau rule minimises.
  const Eigen::VectorXd& criterion() const;
  // After forward(): the terms of eq. (4) at tau (1..tau_max).
  CostTerms terms(int tau) const;
  // After forward(): dE/dx at tau into grad (tau_max): eps dE_g/dx_n + gamma dE_c/dx_n +
  // mu dE_m/dx_n for n < tau, 0 for n >= tau (eq. 5: delta x_n = -grad(n)).
  void gradient(int tau, Eigen::Ref<Eigen::VectorXd> grad);
  // After forward(): each term's gradient alone (for checks and figures).
  TermGradients term_gradients(int tau);

  // forward() then terms() at a given tau (1..tau_max).
  CostTerms cost(const Eigen::Ref<const Eigen::VectorXd>& x, int tau);

  // A binary program ('0' / '1' characters, length 1..tau_max) through the model: its terms at
  // tau = its length (E_m = 0) and its lookahead. Throws std::invalid_argument otherwise.
  ProgramResult score(const std::string& program);
  // The best prefix of a binary program of up to tau_max bits: the prefix of least
  // eps E_g + gamma E_c, scored as score() would (one lookahead).
  ProgramResult score_best_prefix(const std::string& program);

  // The kernel behind forward() / gradient() without their argument checks, for the searches of
  // this library (search.cpp, baselines.cpp). Not an API.
  detail::CostCore& core() { return *core_; }

 private:
  rnn::ForwardModel model_;
  Problem problem_;
  CostConfig config_;
  std::unique_ptr<detail::CostCore> core_;
};

// Motor units as a '0'/'1' string, binarised at 0.5 (x >= 0.5 -> '1'): x_0..x_{length-1}.
std::string binarise(const Eigen::Ref<const Eigen::VectorXd>& x, int length);
// A '0'/'1' program as motor units (0.0 / 1.0), padded with 0.0 to `size` entries (>= length).
Eigen::VectorXd program_units(const std::string& program, int size);

}  // namespace situated::plan
