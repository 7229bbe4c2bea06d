// The planner's search dynamics on the motor units: steepest descent with momentum (section 4.2,
// eq. 6) and the chaotic steepest descent (section 4.3, eqs. 7-8). Every iteration runs the
// cascade forward, chooses tau, back-propagates dE/dx and moves every x_n. The CSD samples the
// motor program at the stable phase of each resistance cycle (omega t = pi / 2 mod 2 pi), binarises
// it at 0.5 and re-scores it as a binary program through the model; the distinct programs are kept
// with their costs and how often each was found. Deterministic: the same model, problem, configs
// and seed give bit-identical trajectories.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/cost.hpp"
#include "situated/plan/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace situated::plan {

// The search, iteration by iteration (Fig. 10: cost history and temporal motor program), every
// record_every iterations from iteration 0.
struct SearchRecord {
  std::vector<int> iteration;    // iteration of each record
  std::vector<int> tau;          // valid length chosen at that iteration
  std::vector<CostTerms> terms;  // eq. (4) at that tau, continuous x
  Eigen::MatrixXd x;             // tau_max x records: the motor units x_n (before the update)
};

// One program sampled at the stable phase (CSD) or at the end (SD).
struct Sample {
  int iteration = 0;     // when
  int tau = 0;           // valid length at that iteration
  CostTerms continuous;  // eq. (4) of the continuous x at that iteration
  int program = -1;      // index into SearchResult::programs of its binarised program
};

// A distinct binary program found by the search.
struct FoundProgram {
  ProgramResult result;     // the program re-scored as binary through the model (E_m = 0)
  int count = 0;            // samples that gave it
  int first_iteration = 0;  // iteration of its first sample
};

struct SearchResult {
  Eigen::VectorXd x;                   // tau_max: motor units after the last iteration
  Eigen::VectorXd velocity;            // tau_max: x' (CSD) or the last Delta x (SD)
  std::vector<Sample> samples;         // in order
  std::vector<FoundProgram> programs;  // distinct programs, in order of first appearance
  int best = -1;                       // index in programs of the least total cost (first on ties)
  SearchRecord record;                 // empty unless record_every > 0
  int iterations = 0;                  // iterations run (fewer than asked only when diverged)
  long long evaluations = 0;           // cascade runs: one per iteration, one per new program scored
  long long model_steps = 0;           // forward steps of the model (cascade and re-scoring)
  long long backward_steps = 0;        // steps back-propagated
  bool diverged = false;               // a motor unit became non-finite
};

// tau_max initial motor units uniform in [lo, hi] from seed (what the searches start from).
Eigen::VectorXd initial_motor_units(int tau_max, double lo, double hi, std::uint64_t seed);

// Steepest descent with momentum (eq. 6) from x0 (tau_max; empty: initial_motor_units() from the
// config). The final x is sampled once, at the last iteration. Throws std::invalid_argument for a
// bad config or x0.
SearchResult run_sd(CostFunction& cost, const SdConfig& config, const Eigen::VectorXd& x0 = {});

// The chaotic steepest descent (eqs. 7-8) from x0 (tau_max; empty: initial_motor_units() from the
// config), velocity 0 at t = 0. Throws std::invalid_argument for a bad config or x0.
SearchResult run_csd(CostFunction& cost, const CsdConfig& config, const Eigen::VectorXd& x0 = {});

// The best program of a search, with the search's iteration, evaluation and step counts. Throws
// std::invalid_argument when the search found none.
ProgramResult best_program(const SearchResult& result);

}  // namespace situated::plan
