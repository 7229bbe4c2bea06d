#pragma once
// The scoring of the learning experiment, free of DDS: mean square prediction error, the
// situating rule applied to any predictor, and the two baselines the model is judged against
// (predict the mean of the training set; a memoryless predictor that knows only the current
// input and decision).
#include <cstddef>
#include <vector>

namespace situated::tools::learn_eval {

using Vec = std::vector<double>;

// One sensory input p_n with the decision x_n taken there.
struct Step {
  Vec p;
  int x = 0;
};

// Mean over steps and units of (a - b)^2; a and b are equally long lists of equally long vectors.
double mse(const std::vector<Vec>& a, const std::vector<Vec>& b);

// Mean of p over the steps.
Vec mean_p(const std::vector<Step>& steps);

// The best a predictor without memory can do with the code: p-hat_{n+1} is the mean next input
// over the training transitions whose current input has the same key (the units in key_units,
// e.g. the lattice address and the terminal flag, rounded to 1e-3) and the same decision; the
// nearest key with that decision when the key was never seen; the mean when the decision was
// never seen either.
class Memoryless {
 public:
  Memoryless(const std::vector<Step>& training, std::vector<int> key_units);
  Vec predict(const Vec& p, int x) const;
  // Closed loop: from p0 and the program, each prediction is the next input.
  std::vector<Vec> lookahead(const Vec& p0, const std::vector<int>& program) const;

 private:
  struct Entry {
    Vec key;
    int x;
    Vec next_sum;
    int count;
  };
  Vec key_of(const Vec& p) const;
  std::vector<int> key_units_;
  std::vector<Entry> entries_;
  Vec mean_;
};

// The situating rule of section 5.1 applied to one-step predictions: errors[j] is the error
// vector of the prediction checked at observation j (observation 0 has none and is skipped).
// Returns the observation count (1-based, as the situator's `steps`) at which every unit was
// below threshold for the `successes`-th time in a row, or 0 if never.
int steps_to_situate(const std::vector<Vec>& errors, double threshold, int successes);

// Open-loop errors |p_{j} - M(p_{j-1}, x_{j-1})| of the memoryless predictor along a travel
// (entry 0 empty).
std::vector<Vec> memoryless_errors(const Memoryless& m, const std::vector<Step>& travel);

}  // namespace situated::tools::learn_eval
