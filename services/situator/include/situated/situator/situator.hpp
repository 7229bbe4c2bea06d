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
  // Contexts followed at once while not situated (beyond the paper, which follows one): the one
  // carried from the last step and hypotheses - 1 fresh random draws, made at a restart and when
  // the situation is lost. Each predicts the next input from its own context; the first whose
  // predictions are good `successes` times in a row is the situation, and the others are
  // dropped. The prediction reported meanwhile is the one of the context that has predicted
  // best so far, chosen before the input it predicts arrives. 1: the paper's single context.
  int hypotheses = 1;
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
  const Eigen::VectorXd& context() const { return h_[lead_].c; }
  size_t followed() const { return h_.size(); }  // contexts followed now (1 while situated)
  const rnn::ForwardModel& model() const { return model_; }
  bool has_state() const { return have_p_; }

 private:
  // One context followed in open loop.
  struct Hypothesis {
    Eigen::VectorXd c;          // c_n
    Eigen::VectorXd predicted;  // p-hat_{n+1} (empty: none made yet)
    Eigen::VectorXd c_next;     // c_{n+1}
    int streak = 0;             // good predictions in a row
    double last_error = 0.0;    // largest unit error of its last prediction
  };
  Hypothesis fresh();           // a random context with no prediction yet
  size_t best() const;          // the hypothesis that has predicted best so far

  rnn::ForwardModel model_;
  SituatorConfig cfg_;
  Rng rng_;
  std::vector<Hypothesis> h_;   // the contexts followed; one while situated
  size_t lead_ = 0;             // whose prediction and context are reported
  Eigen::VectorXd p_;           // p_n of the last observation
  bool have_p_ = false;
  bool situated_ = false;
  int steps_ = 0;
};

}  // namespace situated::situator
