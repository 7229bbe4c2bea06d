// The benchmark's training sequence: a seeded synthetic finite-state environment walked at
// random, like the branch points of the paper's workspace seen through the range sensor (the
// generator of tests/common/rnn/fsm_env.hpp, kept here so the benchmark does not depend on the
// tests). Each state has two successors (x = 0 moves around a ring, x = 1 jumps to a random state)
// and emits a fixed sensory vector of P units in [0.1, 0.9]; with classes < states several states
// share an emission (hidden states: p alone does not tell where the robot is).
#pragma once

#include "situated/core/random.hpp"
#include "situated/rnn/dataset.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace situated::bench_train {

struct FsmEnv {
  std::vector<Eigen::VectorXd> emission;  // per state: p, values in [0.1, 0.9]
  std::vector<std::array<int, 2>> next;   // per state: successor after x = 0 and x = 1
};

inline FsmEnv make_fsm(int states, int p, int classes, std::uint64_t seed) {
  if (states < 1 || p < 1) throw std::invalid_argument("make_fsm: states and p must be >= 1");
  Rng rng(seed);
  const int k = classes > 0 && classes < states ? classes : states;
  std::vector<Eigen::VectorXd> emissions;
  for (int s = 0; s < k; ++s) {
    Eigen::VectorXd e(p);
    for (int i = 0; i < p; ++i) e(i) = rng.uniform(0.1, 0.9);
    emissions.push_back(e);
  }
  FsmEnv env;
  for (int s = 0; s < states; ++s) {
    env.emission.push_back(emissions[static_cast<std::size_t>(s % k)]);
    env.next.push_back({(s + 1) % states, static_cast<int>(rng.below(static_cast<std::uint64_t>(states)))});
  }
  return env;
}

// n samples of a random walk from state 0: x_n fair coin flips, p_n the state's emission.
inline rnn::Dataset walk(const FsmEnv& env, int n, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::Index p = env.emission.front().size();
  rnn::Dataset d{Eigen::MatrixXd(p, n), Eigen::VectorXd(n)};
  int s = 0;
  for (int i = 0; i < n; ++i) {
    d.p.col(i) = env.emission[static_cast<std::size_t>(s)];
    const int x = rng.bernoulli(0.5) ? 1 : 0;
    d.x(i) = x;
    s = env.next[static_cast<std::size_t>(s)][static_cast<std::size_t>(x)];
  }
  return d;
}

}  // namespace situated::bench_train
