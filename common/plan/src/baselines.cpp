#include "situated/plan/baselines.hpp"

#include "situated/core/random.hpp"
#include "situated/plan/detail/cascade.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace situated::plan {

namespace {

// The best-prefix cost of the binary program in x (tau_max units, 0.0 / 1.0): eps E_g + gamma E_c
// at the prefix of least cost, whose length goes to tau.
double best_prefix_cost(detail::CostCore& core, const Eigen::VectorXd& x, int& tau) {
  core.forward(x);
  tau = core.select_prefix();
  return core.terms(tau, true).total;
}

ProgramResult finish(CostFunction& cost, const std::string& program, long long iterations,
                     long long evaluations, long long model_steps) {
  ProgramResult r = cost.score(program);
  r.iterations = iterations;
  r.evaluations = evaluations;
  r.model_steps = model_steps;
  return r;
}

}  // namespace

ProgramResult random_search(CostFunction& cost, const RandomSearchConfig& cfg) {
  validate(cfg);
  detail::CostCore& core = cost.core();
  const int k = cost.tau_max();
  Rng rng(cfg.seed);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
  std::string best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < cfg.iterations; ++i) {
    for (Eigen::Index n = 0; n < k; ++n) x(n) = static_cast<double>(rng.next_u64() >> 63);
    int tau = 0;
    const double j = best_prefix_cost(core, x, tau);
    if (j < best_cost) {
      best_cost = j;
      best = binarise(x, tau);
    }
  }
  return finish(cost, best, cfg.iterations, cfg.iterations, static_cast<long long>(cfg.iterations) * k);
}

ProgramResult simulated_annealing(CostFunction& cost, const AnnealingConfig& cfg) {
  validate(cfg);
  detail::CostCore& core = cost.core();
  const int k = cost.tau_max();
  Rng rng(cfg.seed);
  Eigen::VectorXd x(k);
  for (Eigen::Index n = 0; n < k; ++n) x(n) = static_cast<double>(rng.next_u64() >> 63);
  int tau = 0;
  double current = best_prefix_cost(core, x, tau);
  double best_cost = current;
  std::string best = binarise(x, tau);
  const double ratio = cfg.t_end / cfg.t_start;
  for (int i = 0; i < cfg.iterations; ++i) {
    // geometric cooling: T_i = t_start (t_end / t_start)^(i / (iterations - 1))
    const double frac = cfg.iterations > 1 ? static_cast<double>(i) / (cfg.iterations - 1) : 0.0;
    const double temp = cfg.t_start * std::pow(ratio, frac);
    const Eigen::Index flip = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(k)));
    x(flip) = 1.0 - x(flip);
    const double proposed = best_prefix_cost(core, x, tau);
    const double delta = proposed - current;
    // Metropolis: accept with probability min(1, exp(-delta / T))
    if (delta <= 0.0 || rng.uniform() < std::exp(-delta / temp)) {
      current = proposed;
      if (proposed < best_cost) {
        best_cost = proposed;
        best = binarise(x, tau);
      }
    } else {
      x(flip) = 1.0 - x(flip);
    }
  }
  return finish(cost, best, cfg.iterations, cfg.iterations + 1,
                static_cast<long long>(cfg.iterations + 1) * k);
}

ProgramResult exhaustive_search(CostFunction& cost, const ExhaustiveConfig& cfg) {
  validate(cfg);
  if (cfg.max_length > cost.tau_max())
    throw std::invalid_argument("plan::ExhaustiveConfig.max_length must be <= tau_max = " +
                                std::to_string(cost.tau_max()) + " (got " +
                                std::to_string(cfg.max_length) + ")");
  const rnn::ForwardModel& model = cost.model();
  const Problem& problem = cost.problem();
  const CostConfig& cc = cost.config();
  const int np = model.sizes().p;
  const int nc = model.sizes().c;
  const Eigen::Index l = cc.distance_unit;
  const Eigen::VectorXd goal_w = detail::goal_unit_weights(np, cc);
  // level n - 1 of the tree: one column per program of length n - 1 (the root: p_0, c_0)
  Eigen::MatrixXd p = problem.p0;
  Eigen::MatrixXd c = problem.c0;
  Eigen::VectorXd dist = Eigen::VectorXd::Zero(1);
  double best_cost = std::numeric_limits<double>::infinity();
  int best_len = 0;
  Eigen::Index best_index = 0;
  long long steps = 0;
  for (int n = 1; n <= cfg.max_length; ++n) {
    const Eigen::Index parents = p.cols();
    const Eigen::Index b = 2 * parents;
    // child 2 j + bit continues program j with x_{n-1} = bit (bits read x_0 first, most significant)
    Eigen::MatrixXd pin(np, b);
    Eigen::MatrixXd cin(nc, b);
    Eigen::VectorXd xin(b);
    Eigen::VectorXd dist_in(b);
    for (Eigen::Index j = 0; j < parents; ++j) {
      for (Eigen::Index bit = 0; bit < 2; ++bit) {
        pin.col(2 * j + bit) = p.col(j);
        cin.col(2 * j + bit) = c.col(j);
        xin(2 * j + bit) = static_cast<double>(bit);
        dist_in(2 * j + bit) = dist(j);
      }
    }
    Eigen::MatrixXd pout(np, b);
    Eigen::MatrixXd cout(nc, b);
    // eq. (2), closed loop, every program of length n at once
    rnn::step_batch(model, pin, xin, cin, pout, cout);
    steps += b;
    Eigen::VectorXd dist_out(b);
    for (Eigen::Index j = 0; j < b; ++j) {
      // eq. (4) with E_m = 0: eps E_g(n) + gamma E_c(n)
      const double d = pout(l, j);
      dist_out(j) = dist_in(j) + (cc.distance == DistanceCost::kSquared ? 0.5 * d * d : d);
      // E_g as CostFunction has it (unit weights, the goal context's term)
      const double eg = detail::goal_energy(pout.col(j), problem.goal, goal_w, cout.col(j), problem.goal_context,
                                            cc.goal_context_weight);
      const double e = cc.eps * eg + cc.gamma * dist_out(j);
      if (e < best_cost) {
        best_cost = e;
        best_len = n;
        best_index = j;
      }
    }
    p = std::move(pout);
    c = std::move(cout);
    dist = std::move(dist_out);
  }
  std::string program(static_cast<std::size_t>(best_len), '0');
  for (int m = 0; m < best_len; ++m)
    if ((best_index >> (best_len - 1 - m)) & 1) program[static_cast<std::size_t>(m)] = '1';
  return finish(cost, program, steps, steps, steps);
}

}  // namespace situated::plan
