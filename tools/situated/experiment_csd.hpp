#pragma once
// situated experiment csd: the chaotic steepest descent on a trained forward model, offline (no
// DDS): a checkpoint and the sensory-motor sequence of a learning run; a start state (p_0, c_0)
// from a situated test travel of the last trial and a goal p_d the robot met a few events later.
// Fig. 10 (one CSD run: cost history and temporal motor program), Figs. 12-13 (the d2 study) and
// a planner bake-off (CSD, SD with momentum, random search, annealing, exhaustive search).
// Writes DIR/csd.json and the figures.
#include <cstdint>
#include <string>

namespace CLI { class App; }

namespace situated::tools {

struct CsdOptions {
  std::string checkpoint;       // model.ckpt of the learning run
  std::string sequence;         // learning.json of the learning run
  std::string out = "runs/csd";
  std::uint64_t seed = 1;       // the problem drawn, the searches' initial states and draws
  int iterations = 2500;        // CSD run of Fig. 10 and every search of the bake-off (paper: 2,500)
  int d2_iterations = 40000;    // per d2 value (paper: 40,000)
  int problems = 20;            // further problems of the bake-off
  int lead_min = 2;             // the goal: the event lead_min..lead_max steps after the start
  int lead_max = 5;
  bool plot = true;
};

int run_csd_experiment(const CsdOptions& o);
void add_experiment_csd_command(CLI::App& experiment);

}  // namespace situated::tools
