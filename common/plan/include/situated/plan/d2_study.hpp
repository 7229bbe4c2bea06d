// The parameter study of section 5.3 (Figs. 12 and 13): the CSD run for each d2 of a list on the
// same planning task, the motor program sampled at the stable phase of every cycle (100 samples
// in 40,000 iterations with omega = 2 pi / 400), and for each d2 the number of distinct programs,
// their costs and how often each was repeated.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/cost.hpp"
#include "situated/plan/search.hpp"

#include <vector>

namespace situated::plan {

struct D2Run {
  double d2 = 0.0;                     // the quadratic damping of this run
  int samples = 0;                     // programs sampled at the stable phase
  int distinct = 0;                    // distinct programs among them (Fig. 12)
  std::vector<FoundProgram> programs;  // each with its cost and repeat count (Fig. 13)
  std::vector<int> sequence;           // per sample, its index into programs (the transitions)
  int best = -1;                       // index in programs of the least cost
  bool diverged = false;
};

struct D2Study {
  std::vector<D2Run> runs;  // one per d2, in order
  long long iterations = 0; // CSD iterations run in all
};

// The d2 values of a study config: d2_first + k d2_step, k = 0..d2_count-1.
std::vector<double> d2_values(const D2StudyConfig& study);

// Runs run_csd() with csd (its d2 and iterations replaced by the study's; record off) for each
// d2. Throws std::invalid_argument for a bad config.
D2Study d2_study(CostFunction& cost, const CsdConfig& csd, const D2StudyConfig& study);

}  // namespace situated::plan
