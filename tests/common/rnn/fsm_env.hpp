// A synthetic deterministic finite-state environment for the RNN tests and tools: a graph of
// states with binary transitions (x = 0 / 1), each state emitting a fixed sensory vector in the
// sigmoid range, like the branch points of the paper's workspace seen through the range sensor.
#pragma once

#include "situated/core/random.hpp"
#include "situated/rnn/dataset.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace situated::rnn::test {

struct FsmEnv {
  std::vector<Eigen::VectorXd> emission;  // per state: p, values in [0.1, 0.9]
  std::vector<std::array<int, 2>> next;   // per state: next state after x = 0 and x = 1
};

// x = 0 moves around a ring (so every state is reachable), x = 1 jumps to a random state.
// classes > 0: only that many distinct emissions, state s emitting class s % classes (hidden
// states: the current p does not tell where the robot is).
inline FsmEnv make_fsm(int states, int p, std::uint64_t seed, int classes = 0) {
  Rng rng(seed);
  FsmEnv env;
  const int k = classes > 0 ? classes : states;
  std::vector<Eigen::VectorXd> emissions;
  for (int s = 0; s < k; ++s) {
    Eigen::VectorXd e(p);
    for (int i = 0; i < p; ++i) e(i) = rng.uniform(0.1, 0.9);
    emissions.push_back(e);
  }
  for (int s = 0; s < states; ++s) {
    env.emission.push_back(emissions[static_cast<std::size_t>(s % k)]);
    env.next.push_back({(s + 1) % states, static_cast<int>(rng.below(static_cast<std::uint64_t>(states)))});
  }
  return env;
}

// A random walk of n steps from the start state: x_n fair coin flips, p_n the state's emission.
inline Dataset walk(const FsmEnv& env, int n, int start, Rng& rng) {
  const Eigen::Index p = env.emission.front().size();
  Dataset d{Eigen::MatrixXd(p, n), Eigen::VectorXd(n)};
  int s = start;
  for (int i = 0; i < n; ++i) {
    d.p.col(i) = env.emission[static_cast<std::size_t>(s)];
    const int x = rng.bernoulli(0.5) ? 1 : 0;
    d.x(i) = x;
    s = env.next[static_cast<std::size_t>(s)][static_cast<std::size_t>(x)];
  }
  return d;
}

// MSE per unit of predicting the mean p of `train` for every sample of `test`.
inline double mean_predictor_mse(const Dataset& train, const Dataset& test) {
  const Eigen::VectorXd mean = train.p.rowwise().mean();
  return (test.p.colwise() - mean).squaredNorm() / static_cast<double>(test.p.size());
}

}  // namespace situated::rnn::test
