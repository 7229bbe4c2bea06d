#pragma once
// situated experiment learn: the learning protocol of section 5.1 with every service as a
// process over loopback DDS. The robot wanders; at each trial size the model trainer retrains
// from random weights on the samples so far (a /train_request); then 10 test travels: the
// situator starts from a random context (/situator_command), situates in open loop while the
// robot branches at random, and from the situated state a 7-step lookahead (/lookahead_request)
// is compared with the sensory inputs the robot then meets. Writes DIR/learning.json and the
// figures of Figs. 6 and 7 b; --seeds A..B runs many seeds and writes a summary table.
#include <cstdint>
#include <string>
#include <vector>

namespace CLI { class App; }

namespace situated::tools {

struct LearnOptions {
  std::string workspace;                 // name or path
  uint64_t seed = 1;
  std::string seeds;                     // "A..B": many seeds, one sub-folder each
  std::string out = "runs/learn";
  std::string trials = "49,102,193";     // dataset sizes of the trials (paper: Table 1)
  int tests = 10;                        // test travels per trial (paper: 10)
  int lookahead = 7;                     // steps of the test's motor program (paper: 7)
  int max_steps = 40;                    // open-loop steps before a test counts as not situated
  std::string recipe = "improved";       // improved (warm-up closed loop, stride 2, Adam 0.01, 20 / 6 units, weight decay 0.03) or paper
  bool paper_literal = false;            // the paper's recipe and paper_literal_sets() (docs/DEFAULTS.md)
  std::string train_mode = "closed_loop_free_c0";  // the paper's recipe; or warmup_closed_loop, teacher_forced
  int iterations = 20000;                // BPTT iterations per run (paper: 20,000)
  int max_runs = 5;                      // runs from fresh weights per training at most
  uint32_t codebook_after = 0;           // profiles before the Kohonen map is trained (0: the first trial size)
  double noise_sigma = 0.0;              // m, range-finder noise of the simulator
  double slip_sigma = 0.0;               // wheel slip of the simulator
  int domain = -1;                       // -1: a domain of its own
  double timeout = 1200.0;               // s of wall time per seed
  bool plot = true;
  std::vector<std::string> set;          // "service.param=value": extra parameters for one service
};

// The --set entries that undo our choices beyond the paper's text for the body and the planner
// (docs/DEFAULTS.md, second table): no near-tie rule, no recovery, the paper's tau rule, raw
// motor input, no force past tau, plan once, the goal as p_d alone.
std::vector<std::string> paper_literal_sets();

// Expands o.recipe ("paper" or "improved") into the training mode and --set entries, and
// o.paper_literal into the paper's recipe and paper_literal_sets(); the user's own --set entries
// come after and win. Throws std::invalid_argument for another recipe.
void apply_recipe(LearnOptions& o);

// --recipe and --paper-literal (which excludes --recipe) on an experiment's command.
void add_recipe_options(CLI::App& c, LearnOptions& o, const std::string& recipe_help);

int run_learn(const LearnOptions& o);
void add_experiment_learn_command(CLI::App& experiment);

}  // namespace situated::tools
