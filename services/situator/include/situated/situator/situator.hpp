#pragma once
// The situator of section 4.1: the forward model in open-loop mode follows the robot's travel,
// predicting each next sensory input from the current one and the decision taken; the robot is
// situated once every sensory unit's error is below a threshold several times in succession.
// It loses its situation when a prediction fails and regains it by itself (entrainment,
// section 6). From the current state, closed-loop lookahead gives p-hat for any motor program.
// Pure math over situated_rnn: no DDS, no logging.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "situated/core/random.hpp"
#include "situated/rnn/model.hpp"

namespace situated::situator {

struct SituatorConfig {
  double threshold = 0.15;     // per-unit |p - p-hat| below which a prediction is good (paper: 0.15)
  int successes = 2;           // good predictions in succession to be situated (paper: twice)
  double context_lo = 0.0;     // the random initial context is uniform in [lo, hi]
  double context_hi = 1.0;
  uint64_t seed = 1;           // seeds the initial context
};
SituatorConfig default_situator_config();
void validate(const SituatorConfig& cfg);  // throws std::invalid_argument naming the field

struct Observation {
  std::optional<Eigen::VectorXd> predicted;  // p-hat_n made at the previous step (none at the first)
  Eigen::VectorXd error;                     // |p_n - p-hat_n| per unit (empty at the first)
  bool situated = false;
  int steps = 0;                             // open-loop steps since it was last (re)started or lost
  Eigen::VectorXd context;                   // c_n, the context that goes with p_n
};

class Situator {
 public:
  Situator(rnn::ForwardModel model, const SituatorConfig& cfg);

  // A fresh random context (from the seed and the number of restarts so far).
  void restart();
  // Open-loop step: p_n arrives with the decision x_n taken there. Compares p_n with the
  // prediction made at the previous step, then predicts p-hat_{n+1} from (p_n, x_n, c_n).
  Observation observe(const Eigen::Ref<const Eigen::VectorXd>& p, double x);

  // Closed-loop lookahead from the state of the last observation (p_n, c_n), with the motor
  // program x_n, x_{n+1}, ... : column k of the result is p-hat_{n+k+1}.
  rnn::Rollout lookahead(const std::vector<double>& program) const;

  bool situated() const { return situated_; }
  const Eigen::VectorXd& context() const { return c_; }
  const rnn::ForwardModel& model() const { return model_; }
  bool has_state() const { return have_p_; }

 private:
  rnn::ForwardModel model_;
  SituatorConfig cfg_;
  Rng rng_;
  Eigen::VectorXd c_;           // c_n
  Eigen::VectorXd p_;           // p_n of the last observation
  Eigen::VectorXd predicted_;   // p-hat_{n+1}
  Eigen::VectorXd c_next_;      // c_{n+1}
  bool have_p_ = false;
  bool situated_ = false;
  int streak_ = 0;
  int steps_ = 0;
};

}  // namespace situated::situator
