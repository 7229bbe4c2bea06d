// The binary-program planners of the bake-off: exhaustive search against brute force over the
// cost function and on goals whose answer is known, random search and simulated annealing
// (seeded, and finding the optimum of small problems), and their counts.
#include "plan_test_util.hpp"
#include "toy_env.hpp"

#include "situated/plan/baselines.hpp"
#include "situated/plan/cost.hpp"
#include "situated/rnn/model.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace situated::plan {
namespace {

using test::expect_throw_naming;
using test::random_problem;

std::string bits_of(int value, int length) {
  std::string s(static_cast<std::size_t>(length), '0');
  for (int m = 0; m < length; ++m)
    if ((value >> (length - 1 - m)) & 1) s[static_cast<std::size_t>(m)] = '1';
  return s;
}

// The least score() over every program of length 1..max_length (ties: shorter, then smaller).
ProgramResult brute_force(CostFunction& cost, int max_length) {
  ProgramResult best;
  best.terms.total = std::numeric_limits<double>::infinity();
  for (int len = 1; len <= max_length; ++len)
    for (int v = 0; v < (1 << len); ++v) {
      const ProgramResult r = cost.score(bits_of(v, len));
      if (r.terms.total < best.terms.total) best = r;
    }
  return best;
}

TEST(planBaselines, ExhaustiveMatchesBruteForce) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    for (const DistanceCost dc : {DistanceCost::kSquared, DistanceCost::kLinear}) {
      Rng rng(seed);
      const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 2.0, rng);
      Problem problem = random_problem(rnn::sizes_defaults(), rng);
      CostConfig cfg = cost_config_defaults();
      cfg.tau_max = 8;
      cfg.distance = dc;
      if (dc == DistanceCost::kLinear) {  // and a goal context, weighed as CostFunction weighs it
        problem.goal_context = Eigen::VectorXd::Constant(rnn::sizes_defaults().c, 0.4);
        cfg.goal_context_weight = 1.5;
      }
      CostFunction cost(model, problem, cfg);
      ExhaustiveConfig ex;
      ex.max_length = 8;
      const ProgramResult e = exhaustive_search(cost, ex);
      const ProgramResult b = brute_force(cost, 8);
      EXPECT_NEAR(e.terms.total, b.terms.total, 1e-12);
      EXPECT_EQ(e.program, b.program);
      EXPECT_EQ(e.tau, static_cast<int>(e.program.size()));
      EXPECT_EQ(e.evaluations, (1LL << 9) - 2);
      EXPECT_EQ(e.model_steps, (1LL << 9) - 2);
      EXPECT_EQ(e.predicted.cols(), e.tau);
    }
  }
}

// A goal that is the model's own prediction at the end of a program, gamma = 0: that program is
// the optimum (E = 0), whatever the model.
TEST(planBaselines, ExhaustiveFindsAKnownGoal) {
  Rng rng(6);
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 2.0, rng);
  Problem problem = random_problem(rnn::sizes_defaults(), rng);
  CostConfig cfg = cost_config_defaults();
  cfg.gamma = 0.0;
  for (const std::string target : {"1", "0110", "1011001", "101110010011"}) {
    const rnn::Rollout r = rnn::lookahead(model, problem.p0, problem.c0,
                                          program_units(target, static_cast<int>(target.size())));
    problem.goal = r.p.rightCols(1);
    CostFunction cost(model, problem, cfg);
    ExhaustiveConfig ex;
    ex.max_length = 12;
    const ProgramResult e = exhaustive_search(cost, ex);
    EXPECT_EQ(e.program, target);
    EXPECT_LT(e.terms.total, 1e-26);
  }
}

// Every (start, goal) pair of the toy workspace: the exhaustive optimum is a shortest route on
// the hand-built model.
TEST(planBaselines, ExhaustiveFindsTheShortestRouteOnTheToyWorkspace) {
  const test::ToyEnv env = test::make_toy_env();
  const rnn::ForwardModel hand = test::hand_model(env);
  ExhaustiveConfig ex = exhaustive_config_defaults();
  ex.max_length = test::kOptimisedBuild ? 15 : 8;
  for (int start = 0; start < 5; ++start)
    for (int goal = 0; goal < 5; ++goal) {
      if (goal == start) continue;
      CostFunction cost(hand, test::hand_problem(env, start, goal), cost_config_defaults());
      const ProgramResult e = exhaustive_search(cost, ex);
      EXPECT_EQ(test::run_program(env, start, e.program), goal) << start << " -> " << goal << ": " << e.program;
      EXPECT_EQ(e.tau, test::shortest_steps(env, start, goal)) << start << " -> " << goal << ": " << e.program;
    }
}

// The same on a model trained on the toy workspace's travels.
TEST(planBaselines, ExhaustiveFindsTheShortestRouteThroughATrainedModel) {
  if (!test::kOptimisedBuild) GTEST_SKIP() << "rnn::train is too slow unoptimised; runs in Release";
  const test::ToyEnv env = test::make_toy_env();
  ExhaustiveConfig ex = exhaustive_config_defaults();
  ex.max_length = 15;
  const rnn::ForwardModel trained = test::train_toy_model(env, 4000, 1);
  for (const int goal : {1, 2, 3, 4}) {
    CostFunction cost(trained, test::situated_problem(trained, env, 0, goal, 7), cost_config_defaults());
    const ProgramResult e = exhaustive_search(cost, ex);
    EXPECT_EQ(test::run_program(env, 0, e.program), goal) << e.program;
    EXPECT_EQ(e.tau, test::shortest_steps(env, 0, goal)) << e.program;
  }
}

TEST(planBaselines, RandomSearchAndAnnealingAreSeededAndFindSmallOptima) {
  Rng rng(10);
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 2.0, rng);
  const Problem problem = random_problem(rnn::sizes_defaults(), rng);
  CostConfig cfg = cost_config_defaults();
  cfg.tau_max = 6;
  CostFunction cost(model, problem, cfg);
  ExhaustiveConfig ex;
  ex.max_length = 6;
  const ProgramResult opt = exhaustive_search(cost, ex);

  RandomSearchConfig rs = random_search_config_defaults();
  rs.iterations = 400;
  const ProgramResult a = random_search(cost, rs);
  const ProgramResult a2 = random_search(cost, rs);
  EXPECT_EQ(a.program, a2.program);
  EXPECT_EQ(a.terms.total, a2.terms.total);
  EXPECT_EQ(a.program, opt.program);
  EXPECT_NEAR(a.terms.total, opt.terms.total, 1e-12);
  EXPECT_EQ(a.iterations, 400);
  EXPECT_EQ(a.evaluations, 400);
  EXPECT_EQ(a.model_steps, 400 * 6);

  AnnealingConfig sa = annealing_config_defaults();
  sa.iterations = 400;
  const ProgramResult s = simulated_annealing(cost, sa);
  const ProgramResult s2 = simulated_annealing(cost, sa);
  EXPECT_EQ(s.program, s2.program);
  EXPECT_EQ(s.program, opt.program);
  EXPECT_EQ(s.evaluations, 401);

  // a handful of programs: another seed draws others
  rs.iterations = 3;
  rs.seed = 1;
  const ProgramResult r1 = random_search(cost, rs);
  bool differs = false;
  for (std::uint64_t seed = 2; seed < 8 && !differs; ++seed) {
    rs.seed = seed;
    differs = random_search(cost, rs).program != r1.program;
  }
  EXPECT_TRUE(differs);
}

TEST(planBaselines, BadConfigThrowsNamingTheField) {
  Rng rng(1);
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, rng);
  CostConfig cfg = cost_config_defaults();
  cfg.tau_max = 10;
  CostFunction cost(model, random_problem(rnn::sizes_defaults(), rng), cfg);
  ExhaustiveConfig ex;
  ex.max_length = 11;
  expect_throw_naming([&] { exhaustive_search(cost, ex); }, "max_length");
  ex.max_length = 0;
  expect_throw_naming([&] { exhaustive_search(cost, ex); }, "max_length");
  RandomSearchConfig rs = random_search_config_defaults();
  rs.iterations = 0;
  expect_throw_naming([&] { random_search(cost, rs); }, "RandomSearchConfig.iterations");
  AnnealingConfig sa = annealing_config_defaults();
  sa.t_end = 1.0;
  expect_throw_naming([&] { simulated_annealing(cost, sa); }, "AnnealingConfig.t_end");
  sa = annealing_config_defaults();
  sa.t_start = 0.0;
  expect_throw_naming([&] { simulated_annealing(cost, sa); }, "AnnealingConfig.t_start");
}

}  // namespace
}  // namespace situated::plan
