#pragma once
// The model trainer's trainings, in the order they are to run: a `train_at` size the dataset
// has just reached, or a TrainRequest once the dataset holds the samples it asks for. No DDS and
// no threads: the node calls it under its lock.
//
// A request is answered at most once. The latest request answered is saved with the model
// (Checkpoint::last_request), and the request topic keeps each requester's latest request for
// late joiners, so a trainer restarted during a training receives that request again and runs
// it, while one restarted after answering it knows it is answered.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <vector>

namespace situated::model_trainer {

struct RequestKey {
  uint32_t id = 0;       // TrainRequest.id (> 0); 0: none
  uint32_t samples = 0;  // TrainRequest.samples
  bool operator==(const RequestKey&) const = default;
};

struct TrainingJob {
  size_t samples = 0;
  uint32_t request_id = 0;  // 0: from train_at
};

enum class RequestOutcome {
  kQueued,    // the dataset holds the samples: next() returns it in turn
  kWaiting,   // it runs once the dataset holds them
  kAnswered,  // the latest request answered already: nothing to do
  kRepeat,    // the same request is queued or waiting already
  kInvalid,   // id 0 or fewer than 2 samples
};
const char* to_string(RequestOutcome outcome);

class TrainingQueue {
 public:
  // train_at: sizes at which to train unasked; sizes up to `samples` (the dataset's size now)
  // count as trained. answered: Checkpoint::last_request of the current model, if any.
  TrainingQueue(std::set<size_t> train_at, size_t samples, RequestKey answered);

  RequestOutcome request(uint32_t id, uint32_t samples);
  // The dataset grew to n samples: a train_at size reached and the requests it now satisfies
  // are queued. True if that queued a training.
  bool samples_now(size_t n);
  // The next training to run, removed from the queue.
  std::optional<TrainingJob> next();
  // The training of `job` is over and its model saved with last_request() after this call.
  void finished(const TrainingJob& job);
  RequestKey last_request() const { return answered_; }
  size_t queued() const { return jobs_.size(); }
  size_t waiting() const { return waiting_.size(); }

 private:
  void release();
  std::set<size_t> train_at_;
  std::set<size_t> trained_at_;      // train_at sizes queued or done
  size_t samples_ = 0;
  RequestKey answered_;
  std::deque<TrainingJob> jobs_;
  std::vector<RequestKey> waiting_;  // requests for more samples than there are yet
};

}  // namespace situated::model_trainer
