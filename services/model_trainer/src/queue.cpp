#include "situated/model_trainer/queue.hpp"

#include <algorithm>

namespace situated::model_trainer {

const char* to_string(RequestOutcome outcome) {
  switch (outcome) {
    case RequestOutcome::kQueued: return "queued";
    case RequestOutcome::kWaiting: return "waiting for samples";
    case RequestOutcome::kAnswered: return "answered already";
    case RequestOutcome::kRepeat: return "queued already";
    case RequestOutcome::kInvalid: return "invalid: id must be > 0 and samples >= 2";
  }
  return "?";
}

TrainingQueue::TrainingQueue(std::set<size_t> train_at, size_t samples, RequestKey answered)
    : train_at_(std::move(train_at)), samples_(samples), answered_(answered) {
  for (size_t s : train_at_)
    if (s <= samples_) trained_at_.insert(s);
}

RequestOutcome TrainingQueue::request(uint32_t id, uint32_t samples) {
  if (id == 0 || samples < 2) return RequestOutcome::kInvalid;
  const RequestKey key{id, samples};
  if (key == answered_) return RequestOutcome::kAnswered;
  const bool queued = std::any_of(jobs_.begin(), jobs_.end(), [&](const TrainingJob& j) {
    return j.request_id == id && j.samples == samples;
  });
  if (queued || std::find(waiting_.begin(), waiting_.end(), key) != waiting_.end()) return RequestOutcome::kRepeat;
  if (samples <= samples_) {
    jobs_.push_back({samples, id});
    return RequestOutcome::kQueued;
  }
  waiting_.push_back(key);
  return RequestOutcome::kWaiting;
}

bool TrainingQueue::samples_now(size_t n) {
  const size_t before = jobs_.size();
  samples_ = n;
  if (train_at_.count(n) != 0 && trained_at_.insert(n).second) jobs_.push_back({n, 0});
  release();
  return jobs_.size() > before;
}

void TrainingQueue::release() {
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (it->samples <= samples_) {
      jobs_.push_back({it->samples, it->id});
      it = waiting_.erase(it);
    } else {
      ++it;
    }
  }
}

std::optional<TrainingJob> TrainingQueue::next() {
  if (jobs_.empty()) return std::nullopt;
  const TrainingJob job = jobs_.front();
  jobs_.pop_front();
  return job;
}

void TrainingQueue::finished(const TrainingJob& job) {
  if (job.request_id != 0) answered_ = {job.request_id, static_cast<uint32_t>(job.samples)};
}

}  // namespace situated::model_trainer
