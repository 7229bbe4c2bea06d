#pragma once
// situated experiment retrain: Table 1 again from the sensory-motor sequences that learning
// runs recorded, without the robot or DDS. For each learning.json and each dataset size N it
// trains the forward model on the first N events with the model trainer's own protocol and
// parameters (a recipe and --set model_trainer.X=V), then replays the test of section 5.1 on
// the events after them (retrain_eval.hpp). Deterministic, and 10 seeds take about a minute:
// the tool to compare training recipes, network sizes or ensembles before a live sweep.
// Writes DIR/retrain.json, DIR/summary.md and DIR/retrain.png (error by lookahead step, per-travel MSPE).
#include <cstdint>
#include <string>
#include <vector>

namespace CLI { class App; }

namespace situated::tools {

struct RetrainOptions {
  std::string from;                  // learning.json, a run folder, or a sweep folder (seed-*/)
  std::string out = "runs/retrain";
  std::string samples = "49,102,193";  // dataset sizes (paper: Table 1)
  std::string recipe = "improved";   // improved or paper (as experiment learn)
  int iterations = 20000;            // BPTT iterations per run (paper: 20,000)
  int max_runs = 5;                  // runs from fresh weights per training at most
  int ensemble = 1;                  // models trained per size (member m: train.seed + 1000 m);
                                     // their lookahead is the mean of theirs (beyond the paper)
  int tests = 50;                    // test travels per size (paper: 10)
  int lookahead = 7;                 // steps of each test's motor program (paper: 7)
  int max_steps = 40;                // open-loop steps before a test counts as not situated
  std::string snap;                  // "6,6,6,0,2": closed-loop inputs rounded per unit to that
                                     // many levels (retrain_eval.hpp; "" = off, the paper)
  long test_from = -1;               // first event of the test travels; -1: right after the
                                     // training samples (0: on the training data, to compare)
  int jobs = 2;                      // trainings run at once (threads)
  bool plot = true;                  // DIR/retrain.png (tools/plots/retrain_plot.py)
  std::vector<std::string> set;      // model_trainer.X=V and situator.X=V entries
};

int run_retrain(const RetrainOptions& o);
void add_experiment_retrain_command(CLI::App& experiment);

}  // namespace situated::tools
