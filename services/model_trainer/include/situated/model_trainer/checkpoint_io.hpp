#pragma once
// Forward-model checkpoints: situated.proto.ModelCheckpoint (idl/learning.proto) in a
// CRC-checked single-record file, written atomically; loading validates sizes and values and
// names the file and the field.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "situated/model_trainer/queue.hpp"
#include "situated/rnn/model.hpp"

namespace situated::model_trainer {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  rnn::Sizes sizes;
  Eigen::VectorXd params;
  Eigen::MatrixXd c0;              // C x windows (may be empty)
  std::string train_mode;
  uint64_t iterations = 0;         // over all runs of the training
  uint32_t restarts = 0;           // runs - 1
  double train_seconds = 0.0;      // s, wall time of all runs
  uint32_t request_id = 0;         // the TrainRequest answered (0: train_at)
  RequestKey last_request;         // the latest request answered by this model or an earlier one
  double mse_per_output_unit = 0.0;
  uint32_t samples = 0;
  uint64_t seed = 0;
  uint32_t version = 0;
  uint32_t codebook_version = 0;
};

void save_checkpoint(const std::string& path, const Checkpoint& c);
Checkpoint load_checkpoint(const std::string& path);  // throws CheckpointError
rnn::ForwardModel model_of(const Checkpoint& c);

}  // namespace situated::model_trainer
