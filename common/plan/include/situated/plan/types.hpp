// The planning problem and what the planner returns (section 4.2).
#pragma once

#include <Eigen/Core>

#include <string>

namespace situated::rnn {
struct Sizes;
}

namespace situated::plan {

// Where the planning starts and where it should end.
struct Problem {
  Eigen::VectorXd p0;    // P: sensory input p_0 at the situated branch point (open-loop mode)
  Eigen::VectorXd c0;    // C: context c_0 there
  Eigen::VectorXd goal;  // P: the desired sensory input p_d at the goal
  Eigen::VectorXd goal_context;  // C or empty: the context c_d the model is in at the goal
                                 // (beyond the paper; weighed by CostConfig.goal_context_weight)
};

// Throws std::invalid_argument naming the field ("Problem.goal ...") for a size that differs from
// the model's or a NaN / infinite value.
void validate(const Problem& problem, const rnn::Sizes& sizes);

// The terms of eq. (4) at one tau, unweighted, and their weighted sum.
struct CostTerms {
  double goal = 0.0;          // E_g = 1/2 |p_d - p-hat_tau|^2
  double distance = 0.0;      // E_c over p-hat^l_1..p-hat^l_tau (squared or linear, CostConfig)
  double binarisation = 0.0;  // E_m over x_0..x_{tau-1} (exactly 0 for a binary program)
  double total = 0.0;         // E = eps E_g + gamma E_c + mu E_m
};

// A binary motor program and its cost through the model.
struct ProgramResult {
  std::string program;        // x_0..x_{tau-1}, one '0' (stay on the branch) or '1' (transit) each
  int tau = 0;                // its length: steps from the current point to the goal
  CostTerms terms;            // binarisation 0
  Eigen::MatrixXd predicted;  // P x tau: the lookahead p-hat_1..p-hat_tau
  long long iterations = 0;   // iterations of the search that produced it
  long long evaluations = 0;  // lookaheads run by that search (each scores every prefix it passes)
  long long model_steps = 0;  // forward steps of the model run by that search
};

}  // namespace situated::plan
