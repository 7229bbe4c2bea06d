#include "situated/plan/config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace situated::plan {

namespace {

template <typename T>
[[noreturn]] void fail(const std::string& field, const std::string& what, T value) {
  throw std::invalid_argument("plan::" + field + " " + what + " (got " + std::to_string(value) + ")");
}

void require_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, "must be finite", v);
}

void require_positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(field, "must be finite and > 0", v);
}

void require_non_negative(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail(field, "must be finite and >= 0", v);
}

void require_init_range(const std::string& prefix, double lo, double hi) {
  require_finite(prefix + ".x_init_lo", lo);
  require_finite(prefix + ".x_init_hi", hi);
  if (lo > hi) fail(prefix + ".x_init_hi", "must be >= x_init_lo", hi);
}

}  // namespace

CostConfig cost_config_defaults() {
  CostConfig c;
  c.tau_max = 15;
  c.distance_unit = 3;
  c.eps = 1.0;
  c.gamma = 0.05;
  c.mu = 20.0;
  c.temperature = 0.05;
  c.distance = DistanceCost::kSquared;
  c.tau_rule = TauRule::kGoalAndDistance;
  c.motor_input = MotorInput::kClip;
  c.squash_gain = 4.0;
  return c;
}

CostConfig cost_config_paper() {
  CostConfig c = cost_config_defaults();
  c.tau_rule = TauRule::kFullCost;
  c.motor_input = MotorInput::kRaw;
  return c;
}

SdConfig sd_config_defaults() {
  SdConfig c;
  c.iterations = 2500;
  c.eta = 0.02;
  c.alpha = 0.9;
  c.past_tau = PastTau::kBinarise;
  c.gradient_clip = 20.0;
  c.x_init_lo = 0.4;
  c.x_init_hi = 0.6;
  c.seed = 1;
  c.record_every = 0;
  return c;
}

SdConfig sd_config_paper() {
  SdConfig c = sd_config_defaults();
  c.past_tau = PastTau::kNoForce;
  c.gradient_clip = 0.0;
  return c;
}

CsdConfig csd_config_defaults() {
  CsdConfig c;
  c.iterations = 2500;
  c.m = 1.0;
  c.d0 = 0.1;
  c.d1 = -0.11;
  c.d2 = 3.8;
  c.omega = 2.0 * std::numbers::pi / 400.0;
  c.kappa = 0.001;
  c.dt = 1.0;
  c.integrator = Integrator::kSemiImplicitEuler;
  c.past_tau = PastTau::kBinarise;
  c.gradient_clip = 20.0;
  c.stable_phase = 0.5 * std::numbers::pi;
  c.x_init_lo = 0.4;
  c.x_init_hi = 0.6;
  c.seed = 1;
  c.record_every = 0;
  return c;
}

CsdConfig csd_config_paper() {
  CsdConfig c = csd_config_defaults();
  c.integrator = Integrator::kExplicitEuler;
  c.past_tau = PastTau::kNoForce;
  c.gradient_clip = 0.0;
  return c;
}

RandomSearchConfig random_search_config_defaults() {
  RandomSearchConfig c;
  c.iterations = 2500;
  c.seed = 1;
  return c;
}

AnnealingConfig annealing_config_defaults() {
  AnnealingConfig c;
  c.iterations = 2500;
  c.t_start = 0.1;
  c.t_end = 0.001;
  c.seed = 1;
  return c;
}

ExhaustiveConfig exhaustive_config_defaults() {
  ExhaustiveConfig c;
  c.max_length = 15;
  return c;
}

D2StudyConfig d2_study_config_defaults() {
  D2StudyConfig c;
  c.d2_first = 2.2;
  c.d2_step = 0.4;
  c.d2_count = 9;
  c.iterations = 40000;
  return c;
}

void validate(const CostConfig& c) {
  if (c.tau_max < 1) fail("CostConfig.tau_max", "must be >= 1", c.tau_max);
  if (c.distance_unit < 0) fail("CostConfig.distance_unit", "must be >= 0", c.distance_unit);
  require_non_negative("CostConfig.eps", c.eps);
  require_non_negative("CostConfig.gamma", c.gamma);
  require_non_negative("CostConfig.mu", c.mu);
  require_positive("CostConfig.temperature", c.temperature);
  require_non_negative("CostConfig.goal_distance_weight", c.goal_distance_weight);
  require_non_negative("CostConfig.goal_context_weight", c.goal_context_weight);
  if (c.motor_input == MotorInput::kSquash) require_positive("CostConfig.squash_gain", c.squash_gain);
}

void validate(const SdConfig& c) {
  if (c.iterations < 0) fail("SdConfig.iterations", "must be >= 0", c.iterations);
  require_positive("SdConfig.eta", c.eta);
  if (!std::isfinite(c.alpha) || c.alpha < 0.0 || c.alpha >= 1.0)
    fail("SdConfig.alpha", "must be in [0, 1)", c.alpha);
  require_non_negative("SdConfig.gradient_clip", c.gradient_clip);
  require_init_range("SdConfig", c.x_init_lo, c.x_init_hi);
  if (c.record_every < 0) fail("SdConfig.record_every", "must be >= 0", c.record_every);
}

void validate(const CsdConfig& c) {
  if (c.iterations < 0) fail("CsdConfig.iterations", "must be >= 0", c.iterations);
  require_positive("CsdConfig.m", c.m);
  require_finite("CsdConfig.d0", c.d0);
  require_finite("CsdConfig.d1", c.d1);
  require_non_negative("CsdConfig.d2", c.d2);
  require_positive("CsdConfig.omega", c.omega);
  require_positive("CsdConfig.kappa", c.kappa);
  require_positive("CsdConfig.dt", c.dt);
  require_non_negative("CsdConfig.gradient_clip", c.gradient_clip);
  require_finite("CsdConfig.stable_phase", c.stable_phase);
  require_init_range("CsdConfig", c.x_init_lo, c.x_init_hi);
  if (c.record_every < 0) fail("CsdConfig.record_every", "must be >= 0", c.record_every);
}

void validate(const RandomSearchConfig& c) {
  if (c.iterations < 1) fail("RandomSearchConfig.iterations", "must be >= 1", c.iterations);
}

void validate(const AnnealingConfig& c) {
  if (c.iterations < 1) fail("AnnealingConfig.iterations", "must be >= 1", c.iterations);
  require_positive("AnnealingConfig.t_start", c.t_start);
  require_positive("AnnealingConfig.t_end", c.t_end);
  if (c.t_end > c.t_start) fail("AnnealingConfig.t_end", "must be <= t_start", c.t_end);
}

void validate(const ExhaustiveConfig& c) {
  if (c.max_length < 1 || c.max_length > 20)
    fail("ExhaustiveConfig.max_length", "must be in 1..20", c.max_length);
}

void validate(const D2StudyConfig& c) {
  require_non_negative("D2StudyConfig.d2_first", c.d2_first);
  require_positive("D2StudyConfig.d2_step", c.d2_step);
  if (c.d2_count < 1) fail("D2StudyConfig.d2_count", "must be >= 1", c.d2_count);
  if (c.iterations < 0) fail("D2StudyConfig.iterations", "must be >= 0", c.iterations);
}

}  // namespace situated::plan
