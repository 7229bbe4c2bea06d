#include "situated/situator/episodes.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace situated::situator {

EpisodesConfig default_episodes_config() { return EpisodesConfig{}; }

void validate(const EpisodesConfig& c) {
  if (c.history < 1) throw std::invalid_argument("situator.history must be >= 1");
}

Episodes::Episodes(const SituatorConfig& situator, const EpisodesConfig& cfg) : situator_cfg_(situator), cfg_(cfg) {
  validate(situator_cfg_);
  validate(cfg_);
}

void Episodes::set_model(rnn::ForwardModel model, uint32_t version) {
  situator_.emplace(std::move(model), situator_cfg_);
  model_version_ = version;
}

ResetResult Episodes::reset(uint32_t id, uint32_t from_seq) {
  if (id == 0) throw std::invalid_argument("a RESET needs an id > 0");
  ResetResult r;
  pending_.reset();
  if (from_seq == 0 || history_.empty() || history_.back().seq < from_seq) {
    // At the next input, or at one the robot has not met yet.
    if (from_seq == 0) {
      episode_ = id;
      if (situator_) situator_->restart();
    } else {
      pending_ = Pending{id, from_seq};
      r.pending = true;
    }
    return r;
  }
  episode_ = id;
  if (situator_) situator_->restart();
  auto first = std::find_if(history_.begin(), history_.end(), [&](const Input& in) { return in.seq >= from_seq; });
  r.truncated = first == history_.begin() && first->seq > from_seq;
  if (!situator_) return r;
  for (auto it = first; it != history_.end(); ++it)
    if (it->p.size() == situator_->model().sizes().p) r.replayed.push_back(observe(*it, true));
  return r;
}

std::optional<Step> Episodes::input(const Input& in) {
  if (!in.p.allFinite()) throw std::invalid_argument("p is not finite");
  if (in.decision > 1) throw std::invalid_argument("decision " + std::to_string(in.decision) + " is not 0 or 1");
  if (situator_ && in.p.size() != situator_->model().sizes().p)
    throw std::invalid_argument("p has " + std::to_string(in.p.size()) + " units, the model " +
                                std::to_string(situator_->model().sizes().p));
  history_.push_back(in);
  if (history_.size() > cfg_.history) history_.pop_front();
  if (pending_ && in.seq >= pending_->from_seq) {
    episode_ = pending_->id;
    pending_.reset();
    if (situator_) situator_->restart();
  }
  if (!situator_) return std::nullopt;
  return observe(in, false);
}

namespace {
Eigen::VectorXd finite_vector(const std::vector<float>& v, int n, const char* field) {
  if (static_cast<int>(v.size()) != n)
    throw std::invalid_argument(std::string(field) + ": " + std::to_string(v.size()) + " units, the model has " +
                                std::to_string(n));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) out[i] = v[static_cast<std::size_t>(i)];
  if (!out.allFinite()) throw std::invalid_argument(std::string(field) + ": NaN or infinity");
  return out;
}
}  // namespace

rnn::Rollout Episodes::lookahead(const LookaheadQuery& q) const {
  if (q.program.empty() || q.program.size() > kMaxLookahead)
    throw std::invalid_argument("program: " + std::to_string(q.program.size()) + " steps (1.." +
                                std::to_string(kMaxLookahead) + ")");
  std::vector<double> x(q.program.size());
  for (std::size_t k = 0; k < q.program.size(); ++k) {
    if (q.program[k] > 1) throw std::invalid_argument("program[" + std::to_string(k) + "] is not 0 or 1");
    x[k] = q.program[k];
  }
  if (!situator_) throw std::invalid_argument("no model yet");
  if (q.context.empty() && q.p0.empty()) return situator_->lookahead(x);
  const rnn::Sizes& s = situator_->model().sizes();
  const Eigen::VectorXd c0 = finite_vector(q.context, s.c, "context");
  const Eigen::VectorXd p0 = finite_vector(q.p0, s.p, "p0");
  // eq. (2) in closed loop from the given state.
  return rnn::lookahead(situator_->model(), p0, c0, Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
}

Step Episodes::observe(const Input& in, bool replayed) {
  Step s;
  s.observation = situator_->observe(in.p, in.decision);
  s.input = in;
  // A replayed input is no longer one the robot waits at.
  if (replayed) s.input.awaiting_plan = false;
  s.episode = episode_;
  s.model_version = model_version_;
  s.replayed = replayed;
  return s;
}

}  // namespace situated::situator
