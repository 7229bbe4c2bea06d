#pragma once
// situated experiment attractor: section 6 and Fig. 15 of the paper. Learn (the protocol of
// experiment learn), or take a trained checkpoint; then run the RNN in closed loop with a random
// binary motor program from several initial contexts, drop the transient, and measure whether
// the context orbits reach one invariant set (set distances against the noise floor of one
// orbit's two halves, correlation dimension), and compare the orbit's predicted sensory inputs
// with the environment's own attractor: the true graph's nodes met under random decisions and
// their sensory vectors under the learned codebook. Writes DIR/attractor.json and the figures.
#include <cstdint>
#include <string>
#include <vector>

#include "experiment_learn.hpp"

namespace CLI { class App; }

namespace situated::tools {

struct AttractorOptions {
  LearnOptions learn;              // the learning run (trials default "193", recipe improved)
  std::string checkpoint;          // model.ckpt of a learning run: skip learning
  std::string sequence;            // its learning.json (with --checkpoint)
  std::string codebook;            // its codebook.bin ("": state/encoder/codebook.bin beside the checkpoint)
  int steps = 2000;                // closed-loop forward steps per initial context (paper: 2,000)
  int drop = 100;                  // first steps left out, the transient (paper: 100)
  int contexts = 5;                // initial contexts (paper: "several")
  std::string program = "independent";  // independent: one random program per context; same: one for all
  double branch_probability = 0.5; // p(x = 1) of the random motor program
  bool zero_at_terminal = true;    // x = 0 where the predicted p is a terminal point (as the robot's programs)
  std::vector<int> units{0, 1};    // the two context units of the figure
  int env_steps = 0;               // events of the environment's random walk (0: = steps)
  bool plot = true;
};

int run_attractor(const AttractorOptions& o);
void add_experiment_attractor_command(CLI::App& experiment);

}  // namespace situated::tools
