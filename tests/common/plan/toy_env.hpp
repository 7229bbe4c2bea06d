// A 5-state deterministic toy workspace for the planner tests and tools, and two forward models of
// it: one built by hand (exact, instant) and one trained by rnn::train. Branch points have
// distinct sensory vectors laid out like the project's p (3 lattice units, the travel distance
// p^l at index 3, the terminal flag), every leg the same length, so the cheapest program to a
// goal is the one with the fewest steps.
#pragma once

#include "situated/core/random.hpp"
#include "situated/plan/types.hpp"
#include "situated/rnn/dataset.hpp"
#include "situated/rnn/model.hpp"
#include "situated/rnn/train.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace situated::plan::test {

struct ToyEnv {
  std::vector<Eigen::VectorXd> emission;  // per state: p (5 units)
  std::vector<std::array<int, 2>> next;   // per state: next state after x = 0 and x = 1
};

// next(s, 0) = s + 1 mod 5 (a ring), next(s, 1) = {2, 4, 0, 1, 3}[s]. From state 0 the fewest
// steps are: 1 "0", 2 "1", 3 "10", 4 "01" (each the only program of its length that gets there).
inline ToyEnv make_toy_env() {
  ToyEnv env;
  // corners of the lattice cube: each an extreme point, so one logistic unit can detect it
  const double lattice[5][3] = {{0.1, 0.1, 0.9}, {0.9, 0.1, 0.1}, {0.1, 0.9, 0.1},
                                {0.9, 0.9, 0.9}, {0.1, 0.1, 0.1}};
  const int jump[5] = {2, 4, 0, 1, 3};
  for (int s = 0; s < 5; ++s) {
    Eigen::VectorXd e(5);
    e << lattice[s][0], lattice[s][1], lattice[s][2], 0.5, 0.1;
    env.emission.push_back(e);
    env.next.push_back({(s + 1) % 5, jump[s]});
  }
  return env;
}

// The state after running a program from `start`.
inline int run_program(const ToyEnv& env, int start, const std::string& program) {
  int s = start;
  for (const char ch : program) s = env.next[static_cast<std::size_t>(s)][ch == '1' ? 1u : 0u];
  return s;
}

// Fewest steps from start to goal (breadth-first), -1 if unreachable within 15.
inline int shortest_steps(const ToyEnv& env, int start, int goal) {
  std::vector<int> frontier{start};
  for (int depth = 1; depth <= 15; ++depth) {
    std::vector<int> next;
    for (const int s : frontier)
      for (const int x : {0, 1}) {
        const int t = env.next[static_cast<std::size_t>(s)][static_cast<std::size_t>(x)];
        if (t == goal) return depth;
        next.push_back(t);
      }
    frontier = next;
  }
  return -1;
}

// A random walk of n steps from `start` (fair coin flips); the state after it goes to `end`.
inline rnn::Dataset toy_walk(const ToyEnv& env, int n, int start, Rng& rng, int& end) {
  rnn::Dataset d{Eigen::MatrixXd(5, n), Eigen::VectorXd(n)};
  int s = start;
  for (int i = 0; i < n; ++i) {
    d.p.col(i) = env.emission[static_cast<std::size_t>(s)];
    const int x = rng.bernoulli(0.5) ? 1 : 0;
    d.x(i) = x;
    s = env.next[static_cast<std::size_t>(s)][static_cast<std::size_t>(x)];
  }
  end = s;
  return d;
}

// A 10-12-9 net that implements the workspace by construction. Hidden unit 2 s + b detects
// "p is state s's emission and x = b": its input is K (a_s(p) + c_b(x) - 1.5) with
// a_s(p) = (sum_i (e_si - 0.5)(p_i - 0.5) - 0.16) / 0.32 (1 at e_s, <= 0 at the other corners) and
// c_1 = x, c_0 = 1 - x; its output weights are the logits of the next state's emission. The
// distance and flag units and the context are constants (0.5, 0.1, 0.5). Predictions are within
// ~1e-4 of the emissions for binary programs, and smooth in x between them.
inline rnn::ForwardModel hand_model(const ToyEnv& env, double gain = 20.0) {
  const rnn::Sizes sizes = rnn::sizes_defaults();
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(rnn::param_layout(sizes).size);
  rnn::ParamViews w = rnn::param_views(theta, sizes);
  const auto logit = [](double y) { return std::log(y / (1.0 - y)); };
  for (int s = 0; s < 5; ++s)
    for (int b = 0; b < 2; ++b) {
      const Eigen::Index j = 2 * s + b;
      const Eigen::VectorXd& e = env.emission[static_cast<std::size_t>(s)];
      double offset = 0.0;
      for (Eigen::Index i = 0; i < 3; ++i) {
        w.w1(j, i) = gain * (e(i) - 0.5) / 0.32;
        offset += 0.5 * (e(i) - 0.5);
      }
      w.w1(j, 5) = gain * (b == 1 ? 1.0 : -1.0);
      w.b1(j) = gain * (-(offset + 0.16) / 0.32 + (b == 1 ? 0.0 : 1.0) - 1.5);
      const Eigen::VectorXd& next = env.emission[static_cast<std::size_t>(env.next[static_cast<std::size_t>(s)][static_cast<std::size_t>(b)])];
      for (Eigen::Index i = 0; i < 3; ++i) w.w2(i, j) = logit(next(i));
    }
  w.b1(10) = -gain;  // unused hidden units: off
  w.b1(11) = -gain;
  w.b2(3) = logit(0.5);  // p^l: every leg the same length
  w.b2(4) = logit(0.1);  // terminal flag: a branch everywhere
  return rnn::ForwardModel(sizes, theta);
}

// The situated state of the hand-built model at `state` (its context is unused).
inline Problem hand_problem(const ToyEnv& env, int state, int goal) {
  Problem pr;
  pr.p0 = env.emission[static_cast<std::size_t>(state)];
  pr.c0 = Eigen::VectorXd::Constant(4, 0.5);
  pr.goal = env.emission[static_cast<std::size_t>(goal)];
  return pr;
}

// The paper's 10-12-9 net trained on a 200-sample walk (entrainment then closed loop, 15-step
// windows: the cascade of the planner is 15 steps long).
inline rnn::ForwardModel train_toy_model(const ToyEnv& env, int iterations, std::uint64_t seed) {
  Rng rng(seed);
  int end = 0;
  const rnn::Dataset data = toy_walk(env, 200, 0, rng, end);
  rnn::TrainConfig cfg = rnn::train_config_defaults();
  cfg.mode = rnn::TrainMode::kWarmupClosedLoop;
  cfg.warmup = 5;
  cfg.lookahead = 10;
  cfg.iterations = iterations;
  cfg.seed = seed;
  return rnn::train(data, rnn::sizes_defaults(), cfg).trained.model;
}

// The situated state at `state`: the model entrained (open loop) on a walk of `steps` from
// state 0 that ends in `state` (walks are redrawn until one does); p0 is that state's emission.
inline Problem situated_problem(const rnn::ForwardModel& model, const ToyEnv& env, int state,
                                int goal, std::uint64_t seed, int steps = 12) {
  Rng rng(seed);
  for (;;) {
    int end = 0;
    const rnn::Dataset d = toy_walk(env, steps + 1, 0, rng, end);
    // the state at sample `steps` is d's last column
    const Eigen::VectorXd last = d.p.col(steps);
    if ((last - env.emission[static_cast<std::size_t>(state)]).norm() > 1e-12) continue;
    const rnn::Rollout r = rnn::open_loop(model, d.p.leftCols(steps), d.x.head(steps),
                                          Eigen::VectorXd::Constant(model.sizes().c, 0.5));
    Problem pr;
    pr.p0 = last;
    pr.c0 = r.c.col(steps - 1);
    pr.goal = env.emission[static_cast<std::size_t>(goal)];
    return pr;
  }
}

}  // namespace situated::plan::test
