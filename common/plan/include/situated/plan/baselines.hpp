// Planners to compare the chaotic search with (section 4.3: "an exhaustive random search in the
// binary space of the motor programs"): random search, simulated annealing and exhaustive search
// over binary programs, all on the same cost through the model as CostFunction::score() (eq. 4
// with E_m = 0: eps E_g + gamma E_c at tau = the program's length). Seeded and deterministic.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/cost.hpp"
#include "situated/plan/types.hpp"

namespace situated::plan {

// config.iterations programs of tau_max fair bits (situated::Rng), each scored on its best prefix;
// returns the least-cost prefix seen (first on ties). evaluations = iterations lookaheads of
// tau_max steps.
ProgramResult random_search(CostFunction& cost, const RandomSearchConfig& config);

// Simulated annealing over tau_max-bit programs on the best-prefix cost: a random initial
// program, then per move one uniformly chosen bit flipped, accepted with probability
// min(1, exp(-(E' - E) / T_k)), T_k = t_start (t_end / t_start)^(k / (iterations - 1)). Returns the
// least-cost prefix seen. evaluations = iterations + 1 lookaheads.
ProgramResult simulated_annealing(CostFunction& cost, const AnnealingConfig& config);

// Every program of length 1..max_length, as a binary tree of batched model steps
// (rnn::step_batch over all 2^n programs of length n, children sharing their parent's state):
// returns the least-cost program (ties: the shorter, then the smaller binary number), re-scored
// by CostFunction::score(). evaluations = programs scored, 2^(max_length+1) - 2, as many model steps.
ProgramResult exhaustive_search(CostFunction& cost, const ExhaustiveConfig& config);

}  // namespace situated::plan
