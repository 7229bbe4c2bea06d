// Sensory-motor sequences: what the robot records while it wanders (one pair per branch event).
#pragma once

#include "situated/rnn/model.hpp"

#include <Eigen/Core>

namespace situated::rnn {

// One long sequence of (p_n, x_n), n = 0..N-1.
struct Dataset {
  Eigen::MatrixXd p;  // P x N: column n is the sensory input p_n, in the sigmoid range (0, 1)
  Eigen::VectorXd x;  // N: the motor command x_n taken at step n (0 or 1 in the paper)
  Eigen::Index size() const { return p.cols(); }
};

// Throws std::invalid_argument unless p has sizes.p rows, x has one entry per column of p and
// every value is finite.
void validate(const Dataset& data, const Sizes& sizes);

// Samples [start, start + length) of a dataset: one sub-sequence trained as one cascade.
struct Window {
  Eigen::Index start = 0;   // first sample
  Eigen::Index length = 0;  // samples (length - 1 predictions)
  bool operator==(const Window&) const = default;
};

}  // namespace situated::rnn
