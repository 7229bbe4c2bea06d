#include "situated/situator/situator.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace situated::situator {

SituatorConfig default_situator_config() { return SituatorConfig{}; }

void validate(const SituatorConfig& c) {
  if (!(c.threshold > 0.0)) throw std::invalid_argument("situator.threshold must be > 0");
  if (c.successes < 1) throw std::invalid_argument("situator.successes must be >= 1");
  if (c.hypotheses < 1) throw std::invalid_argument("situator.hypotheses must be >= 1");
  if (!(c.context_hi >= c.context_lo)) throw std::invalid_argument("situator.context_hi must be >= context_lo");
}

Situator::Situator(rnn::ForwardModel model, const SituatorConfig& cfg)
    : model_(std::move(model)), cfg_(cfg), rng_(cfg.seed) {
  validate(cfg_);
  restart();
}

Situator::Hypothesis Situator::fresh() {
  Hypothesis h;
  h.c.resize(model_.sizes().c);
  for (Eigen::Index i = 0; i < h.c.size(); ++i) h.c[i] = rng_.uniform(cfg_.context_lo, cfg_.context_hi);
  return h;
}

void Situator::restart() {
  h_.clear();
  for (int k = 0; k < cfg_.hypotheses; ++k) h_.push_back(fresh());
  lead_ = 0;
  have_p_ = false;
  situated_ = false;
  steps_ = 0;
}

size_t Situator::best() const {
  // The longest run of good predictions, then the smallest last error; the carried one first.
  size_t b = 0;
  for (size_t k = 1; k < h_.size(); ++k) {
    const Hypothesis& a = h_[k];
    const Hypothesis& o = h_[b];
    if (a.predicted.size() == 0) continue;
    if (o.predicted.size() == 0 || a.streak > o.streak || (a.streak == o.streak && a.last_error < o.last_error)) b = k;
  }
  return b;
}

Observation Situator::observe(const Eigen::Ref<const Eigen::VectorXd>& p, double x) {
  if (p.size() != model_.sizes().p)
    throw std::invalid_argument("situator: p has " + std::to_string(p.size()) + " units, the model " +
                                std::to_string(model_.sizes().p));
  Observation o;
  if (have_p_) {
    // The prediction of p_n reported is the one of the context chosen before p_n arrived.
    o.predicted = h_[lead_].predicted;
    o.error = (p - h_[lead_].predicted).cwiseAbs();
    // Each context carried over: c_n = the context output of its previous step. Good once every
    // unit's error is below the threshold; `successes` in a row make the situation.
    for (Hypothesis& h : h_) {
      if (h.predicted.size() == 0) continue;  // drawn at this step: it predicts from p_n on
      h.c = h.c_next;
      h.last_error = (p - h.predicted).cwiseAbs().maxCoeff();
      h.streak = h.last_error < cfg_.threshold ? h.streak + 1 : 0;
    }
    if (situated_ && h_[lead_].streak == 0) {
      // Lost: the count starts again, and fresh contexts join the carried one.
      situated_ = false;
      steps_ = 0;
      while (static_cast<int>(h_.size()) < cfg_.hypotheses) h_.push_back(fresh());
    }
    lead_ = best();
    if (!situated_ && h_[lead_].streak >= cfg_.successes) {
      situated_ = true;
      if (lead_ != 0) std::swap(h_.front(), h_[lead_]);  // the situation alone is followed on
      h_.resize(1);
      lead_ = 0;
    }
  }
  ++steps_;
  p_ = p;
  have_p_ = true;
  // eq. (2) in open loop: p-hat_{n+1}, c_{n+1} from the actual p_n, x_n and c_n, per context.
  for (Hypothesis& h : h_) {
    rnn::StepOutput next = rnn::step(model_, p_, x, h.c);
    h.predicted = std::move(next.p);
    h.c_next = std::move(next.c);
  }
  o.situated = situated_;
  o.steps = steps_;
  o.context = h_[lead_].c;
  return o;
}

rnn::Rollout Situator::lookahead(const std::vector<double>& program) const {
  if (!have_p_) throw std::logic_error("situator: lookahead before any observation");
  const Eigen::Map<const Eigen::VectorXd> x(program.data(), static_cast<Eigen::Index>(program.size()));
  return rnn::lookahead(model_, p_, h_[lead_].c, x);
}

}  // namespace situated::situator
