#include "situated/situator/situator.hpp"

#include <stdexcept>
#include <string>

namespace situated::situator {

SituatorConfig default_situator_config() { return SituatorConfig{}; }

void validate(const SituatorConfig& c) {
  if (!(c.threshold > 0.0)) throw std::invalid_argument("situator.threshold must be > 0");
  if (c.successes < 1) throw std::invalid_argument("situator.successes must be >= 1");
  if (!(c.context_hi >= c.context_lo)) throw std::invalid_argument("situator.context_hi must be >= context_lo");
}

Situator::Situator(rnn::ForwardModel model, const SituatorConfig& cfg)
    : model_(std::move(model)), cfg_(cfg), rng_(cfg.seed) {
  validate(cfg_);
  restart();
}

void Situator::restart() {
  c_.resize(model_.sizes().c);
  for (Eigen::Index i = 0; i < c_.size(); ++i) c_[i] = rng_.uniform(cfg_.context_lo, cfg_.context_hi);
  have_p_ = false;
  situated_ = false;
  streak_ = 0;
  steps_ = 0;
}

Observation Situator::observe(const Eigen::Ref<const Eigen::VectorXd>& p, double x) {
  if (p.size() != model_.sizes().p)
    throw std::invalid_argument("situator: p has " + std::to_string(p.size()) + " units, the model " +
                                std::to_string(model_.sizes().p));
  Observation o;
  if (have_p_) {
    // The context carried over: c_n = the context output of the previous step.
    c_ = c_next_;
    o.predicted = predicted_;
    o.error = (p - predicted_).cwiseAbs();
    // Situated once every unit's error is below the threshold `successes` times in a row;
    // a failed prediction loses it and the count starts again.
    if (o.error.maxCoeff() < cfg_.threshold) {
      ++streak_;
    } else {
      streak_ = 0;
      if (situated_) steps_ = 0;
    }
    situated_ = streak_ >= cfg_.successes;
  }
  ++steps_;
  p_ = p;
  have_p_ = true;
  // eq. (2) in open loop: p-hat_{n+1}, c_{n+1} from the actual p_n, x_n and c_n.
  rnn::StepOutput next = rnn::step(model_, p_, x, c_);
  predicted_ = std::move(next.p);
  c_next_ = std::move(next.c);
  o.situated = situated_;
  o.steps = steps_;
  o.context = c_;
  return o;
}

rnn::Rollout Situator::lookahead(const std::vector<double>& program) const {
  if (!have_p_) throw std::logic_error("situator: lookahead before any observation");
  const Eigen::Map<const Eigen::VectorXd> x(program.data(), static_cast<Eigen::Index>(program.size()));
  return rnn::lookahead(model_, p_, c_, x);
}

}  // namespace situated::situator
