// The planner's iteration allocates nothing: the cascade's forward and backward passes, the cost
// and its gradient, and the SD and CSD steps run with Eigen's run-time allocation check armed.
// This executable links no other code built with Eigen (the check changes Eigen's inline
// functions), so it drives the header-only kernel directly with random weights.
// Eigen's checks are eigen_assert()s, compiled out under NDEBUG: this one stays on in Release.
#include <cstdio>
#include <cstdlib>
#define eigen_assert(x)                                              \
  do {                                                               \
    if (!(x)) {                                                      \
      std::fprintf(stderr, "eigen_assert failed: %s\n", #x);         \
      std::abort();                                                  \
    }                                                                \
  } while (false)
#define EIGEN_RUNTIME_NO_MALLOC
#include "situated/core/random.hpp"
#include "situated/plan/detail/cascade.hpp"
#include "situated/plan/detail/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace situated::plan {
namespace {

Eigen::MatrixXd random_matrix(Eigen::Index r, Eigen::Index c, Rng& rng) {
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-1.0, 1.0);
  return m;
}

Eigen::VectorXd random_vector(Eigen::Index n, Rng& rng) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = rng.uniform(-1.0, 1.0);
  return v;
}

// Filled by hand: config.cpp (the defaults) is not linked here.
CostConfig cost_config(MotorInput input, TauRule rule) {
  CostConfig c;
  c.tau_max = 15;
  c.distance_unit = 3;
  c.eps = 1.0;
  c.gamma = 0.05;
  c.mu = 20.0;
  c.temperature = 0.05;
  c.distance = DistanceCost::kSquared;
  c.tau_rule = rule;
  c.motor_input = input;
  c.squash_gain = 4.0;
  return c;
}

void run_without_allocation(int p, int c, int h, MotorInput input, TauRule rule) {
  Rng rng(3);
  const CostConfig cc = cost_config(input, rule);
  std::unique_ptr<detail::CascadeKernel> kernel = detail::make_cascade(
      p, c, h, random_matrix(h, p + 1 + c, rng), random_vector(h, rng),
      random_matrix(p + c, h, rng), random_vector(p + c, rng),
      Eigen::VectorXd::Constant(p, 0.4), Eigen::VectorXd::Constant(c, 0.6), cc.tau_max);
  detail::CostCore core(std::move(kernel), cc, Eigen::VectorXd::Constant(p, 0.3));
  CsdConfig csd;
  csd.m = 1.0;
  csd.d0 = 0.1;
  csd.d1 = -0.11;
  csd.d2 = 3.8;
  csd.omega = 2.0 * std::numbers::pi / 400.0;
  csd.kappa = 0.001;
  csd.dt = 1.0;
  csd.gradient_clip = 20.0;
  csd.stable_phase = 0.5 * std::numbers::pi;
  SdConfig sd;
  sd.eta = 0.02;
  sd.alpha = 0.9;
  sd.gradient_clip = 20.0;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(cc.tau_max, 0.5);
  for (Eigen::Index n = 0; n < x.size(); ++n) x(n) = rng.uniform(0.3, 0.7);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(cc.tau_max);
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(cc.tau_max);
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(cc.tau_max);
  Eigen::VectorXd binary = Eigen::VectorXd::Zero(cc.tau_max);
  double sink = 0.0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 500; ++i) {
    core.forward(x);
    const int tau = core.select_tau();
    core.gradient(tau, cc.eps, cc.gamma, cc.mu, grad);
    sink += core.terms(tau).total + core.predicted()(0, tau - 1) + core.criterion()(0);
    sink += static_cast<double>(detail::stable_phase_cycle(csd, i));
    if (i % 2 == 0) {
      detail::csd_step(csd, cc.mu, cc.temperature, i, tau, grad, x, v);
    } else {
      detail::sd_step(sd, cc.mu, cc.temperature, tau, grad, x, dx);
    }
    // a binary program's best prefix, as the baselines score it
    for (Eigen::Index n = 0; n < x.size(); ++n) binary(n) = x(n) >= 0.5 ? 1.0 : 0.0;
    core.forward(binary, cc.tau_max);
    sink += core.terms(core.select_prefix(), true).total;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_TRUE(x.allFinite());
}

TEST(planNoAlloc, PaperNetIterationDoesNotAllocate) {
  run_without_allocation(5, 4, 12, MotorInput::kClip, TauRule::kGoalAndDistance);
  run_without_allocation(5, 4, 12, MotorInput::kSquash, TauRule::kFullCost);
}

TEST(planNoAlloc, DynamicSizeIterationDoesNotAllocate) {
  run_without_allocation(4, 3, 7, MotorInput::kRaw, TauRule::kFullCost);
  run_without_allocation(4, 3, 7, MotorInput::kClip, TauRule::kGoalAndDistance);
}

}  // namespace
}  // namespace situated::plan
