#pragma once
// The situator service's state, apart from DDS: the situator of the latest model, the episode
// the situations belong to (the id of the last RESET), and the inputs kept so that an episode
// can start at an input already passed. A RESET names the input it starts at (from_seq), so the
// same travel is situated whatever the wall time between the robot and the one who asked:
// from_seq ahead of the robot waits for it; one behind it is replayed from the kept inputs.
// No DDS, no logging.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "situated/situator/situator.hpp"

namespace situated::situator {

struct EpisodesConfig {
  std::size_t history = 20000;  // inputs kept for a RESET at an input already passed (events)
};
EpisodesConfig default_episodes_config();
void validate(const EpisodesConfig& cfg);  // throws std::invalid_argument naming the field

// One sensory input as the situator keeps it.
struct Input {
  uint32_t seq = 0;
  Eigen::VectorXd p;
  uint8_t decision = 0;
  bool awaiting_plan = false;
  int32_t stamp_sec = 0;
  uint32_t stamp_nanosec = 0;
  std::string frame;
};

// One situation to publish: the input, what the situator made of it, and its episode.
struct Step {
  Input input;
  Observation observation;
  uint32_t episode = 0;
  uint32_t model_version = 0;
  bool replayed = false;  // met before the RESET that started this episode
};

// What a RESET did.
struct ResetResult {
  std::vector<Step> replayed;  // the kept inputs from from_seq on, situated again
  bool pending = false;        // from_seq is ahead: the episode starts when that input arrives
  bool truncated = false;      // from_seq is older than every kept input: started at the oldest
};

// A lookahead request (section 4.1, the closed loop): the motor program, and the state to start
// from (both empty: the situator's current state).
struct LookaheadQuery {
  std::vector<uint8_t> program;  // each 0 or 1, 1..kMaxLookahead steps
  std::vector<float> context;    // c_0, C units
  std::vector<float> p0;         // p_0, P units
};
inline constexpr std::size_t kMaxLookahead = 1000;  // steps: a bound on a reply's size, far above tau_max = 15

class Episodes {
 public:
  Episodes(const SituatorConfig& situator, const EpisodesConfig& cfg);

  // A new model: situating starts again from a random context at the next input (the episode
  // stays the same).
  void set_model(rnn::ForwardModel model, uint32_t version);
  // RESET `id` (> 0) at the input with seq from_seq (0: the next input).
  ResetResult reset(uint32_t id, uint32_t from_seq);
  // A sensory input in the robot's order. Kept, and situated when there is a model. Throws
  // std::invalid_argument (nothing kept) when p does not fit the model or is not finite.
  std::optional<Step> input(const Input& in);
  // eq. (2) in closed loop for the query; throws std::invalid_argument naming the field when the
  // program or the state is bad, or when there is no model yet.
  rnn::Rollout lookahead(const LookaheadQuery& q) const;

  const Situator* situator() const { return situator_ ? &*situator_ : nullptr; }
  uint32_t model_version() const { return model_version_; }
  uint32_t episode() const { return episode_; }
  std::size_t kept() const { return history_.size(); }

 private:
  Step observe(const Input& in, bool replayed);

  SituatorConfig situator_cfg_;
  EpisodesConfig cfg_;
  std::optional<Situator> situator_;
  uint32_t model_version_ = 0;
  uint32_t episode_ = 0;
  struct Pending {
    uint32_t id, from_seq;
  };
  std::optional<Pending> pending_;
  std::deque<Input> history_;
};

}  // namespace situated::situator
