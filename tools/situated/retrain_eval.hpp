#pragma once
// The test of section 5.1 replayed offline on a recorded sensory-motor sequence (no DDS): a
// forward model follows the recorded travel from a random context in open loop until it is
// situated (every unit's error below the threshold `successes` times in succession, the
// situator's own rule and code), then looks ahead closed-loop under the decisions the robot
// took next and is compared with the inputs it met. Test travels follow one another along the
// sequence, as they do when the robot keeps wandering. Deterministic: the same model, sequence
// and seed give the same numbers, so recipes can be compared without the run-to-run spread of
// the live protocol.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "situated/rnn/model.hpp"
#include "situated/situator/situator.hpp"

namespace situated::tools::retrain {

// One branch event of the recorded sequence: p_n and the decision x_n taken there.
struct Event {
  Eigen::VectorXd p;
  int x = 0;
};

struct TestConfig {
  int tests = 50;             // test travels (paper: 10; more lowers the spread of the mean)
  int lookahead = 7;          // steps of each motor program (paper: 7)
  int max_steps = 40;         // open-loop steps before a travel counts as not situated
  situator::SituatorConfig situator = situator::default_situator_config();  // rule and seed
  std::vector<int> key_units{0, 1, 2, 4};  // the memoryless baseline's key (lattice, flag)
  std::size_t end = 0;        // travels use events before this one only (0: the whole sequence)
  // Beyond the paper: in the closed loop the prediction fed back as the next input is first
  // rounded, unit u to the nearest of snap_levels[u] values evenly spread over [0.1, 0.9] (the
  // lattice coordinates and the terminal flag take only such values); 0 or a missing entry
  // leaves the unit as predicted. The scored prediction is never rounded.
  std::vector<int> snap_levels;
};
TestConfig test_config_defaults();

struct TestTravel {
  std::size_t start = 0;        // index of the first event of the travel in the sequence
  bool situated = false;
  int steps = 0;                // open-loop steps to situate (max_steps when never)
  std::size_t situated_at = 0;  // index of the event it was situated at (when situated)
  double mspe = 0.0;            // lookahead mean square error per sensory unit (when situated)
  std::vector<double> step_mse; // the same per lookahead step 1..lookahead (when situated)
  std::vector<double> unit_mse; // the same per sensory unit (when situated)
  double mspe_mean_baseline = 0.0;  // predicting the training set's mean p
  double mspe_memoryless = 0.0;     // the memoryless predictor in closed loop
  double one_step_after_situated = 0.0;  // open-loop one-step error over the lookahead's steps
  int memoryless_steps = 0;     // the memoryless predictor's steps to situate (0: never)
};

struct Evaluation {
  std::vector<TestTravel> travels;
  int situated = 0;
  double mspe = 0.0;                // mean over the situated travels (NaN when none)
  double avg_steps = 0.0;           // mean over all travels (unsituated ones count max_steps)
  double mspe_mean_baseline = 0.0;
  double mspe_memoryless = 0.0;
  double one_step_after_situated = 0.0;
  double avg_memoryless_steps = 0.0;  // over the travels where it situated (NaN when none)
};

// Tests `models` (one, or an ensemble: each member follows the travel with its own context, the
// ensemble's prediction is the members' mean, judged by the situating rule, and in the closed
// loop that mean is fed back to every member) on
// sequence[first..end); the baselines come from sequence[0..train_samples). Stops early when the
// events run out (fewer travels then; a travel cut short is dropped). Throws std::invalid_argument on empty models, mismatched
// sizes, train_samples < 2 or first beyond the sequence.
Evaluation evaluate(const std::vector<rnn::ForwardModel>& models, const std::vector<Event>& sequence,
                    std::size_t train_samples, std::size_t first, const TestConfig& cfg);

}  // namespace situated::tools::retrain
