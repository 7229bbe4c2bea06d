// The cost of eq. (4) through the cascade: every term's gradient against central finite
// differences, the cascade against rnn::lookahead, the choice of tau, E_m against its integral,
// the logistic, binary scoring, and bad input.
#include "plan_test_util.hpp"

#include "situated/plan/cost.hpp"
#include "situated/plan/detail/cascade.hpp"
#include "situated/plan/detail/logistic.hpp"
#include "situated/rnn/model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace situated::plan {
namespace {

using test::expect_throw_naming;
using test::random_problem;

struct GradCase {
  const char* name;
  rnn::Sizes sizes;
  MotorInput input;
  DistanceCost distance;
  double x_lo;  // motor units drawn uniform in [x_lo, x_hi]
  double x_hi;
  double goal_distance_weight = 1.0;
  double goal_context_weight = 0.0;  // > 0: the problem has a goal context
};

void PrintTo(const GradCase& c, std::ostream* os) { *os << c.name; }

class GradientTest : public ::testing::TestWithParam<GradCase> {};

// dE_g/dx_n, dE_c/dx_n, dE_m/dx_n and dE/dx_n against central differences of the terms at a
// fixed tau, for several tau.
TEST_P(GradientTest, EveryTermMatchesCentralDifferences) {
  const GradCase& tc = GetParam();
  Rng rng(11);
  const rnn::ForwardModel model = rnn::ForwardModel::random(tc.sizes, 1.5, rng);
  Problem problem = random_problem(tc.sizes, rng);
  if (tc.goal_context_weight > 0.0) {
    problem.goal_context.resize(tc.sizes.c);
    for (Eigen::Index i = 0; i < tc.sizes.c; ++i) problem.goal_context(i) = rng.uniform(0.1, 0.9);
  }
  CostConfig cfg = cost_config_defaults();
  cfg.goal_context_weight = tc.goal_context_weight;
  cfg.tau_max = 9;
  cfg.distance_unit = tc.sizes.p - 1;
  cfg.motor_input = tc.input;
  cfg.distance = tc.distance;
  cfg.goal_distance_weight = tc.goal_distance_weight;
  CostFunction cost(model, problem, cfg);
  Eigen::VectorXd x(cfg.tau_max);
  for (Eigen::Index n = 0; n < x.size(); ++n) x(n) = rng.uniform(tc.x_lo, tc.x_hi);
  const double h = 1e-6;
  double worst = 0.0;
  for (const int tau : {1, 4, 9}) {
    cost.forward(x);
    const TermGradients g = cost.term_gradients(tau);
    Eigen::VectorXd total(cfg.tau_max);
    cost.forward(x);
    cost.gradient(tau, total);
    for (Eigen::Index n = 0; n < x.size(); ++n) {
      Eigen::VectorXd xp = x;
      Eigen::VectorXd xm = x;
      xp(n) += h;
      xm(n) -= h;
      const CostTerms tp = cost.cost(xp, tau);
      const CostTerms tm = cost.cost(xm, tau);
      const double fd_goal = (tp.goal - tm.goal) / (2 * h);
      const double fd_dist = (tp.distance - tm.distance) / (2 * h);
      const double fd_bin = (tp.binarisation - tm.binarisation) / (2 * h);
      const double fd_total = (tp.total - tm.total) / (2 * h);
      const auto check = [&](double analytic, double fd, const char* term) {
        const double err = std::abs(analytic - fd) / std::max(1.0, std::abs(fd));
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << term << " tau " << tau << " n " << n << ": " << analytic << " vs " << fd;
      };
      check(g.goal(n), fd_goal, "E_g");
      check(g.distance(n), fd_dist, "E_c");
      check(g.binarisation(n), fd_bin, "E_m");
      check(total(n), fd_total, "E");
      if (n >= tau) {
        // eq. (5): no update for n >= tau
        EXPECT_EQ(g.goal(n), 0.0);
        EXPECT_EQ(g.distance(n), 0.0);
        EXPECT_EQ(g.binarisation(n), 0.0);
        EXPECT_EQ(total(n), 0.0);
      }
    }
    // the weighted sum is the sum of the weighted terms
    const Eigen::VectorXd sum = cfg.eps * g.goal + cfg.gamma * g.distance + cfg.mu * g.binarisation;
    EXPECT_LT((sum - total).cwiseAbs().maxCoeff(), 1e-12);
  }
  std::ostringstream w;
  w << std::scientific << worst;
  RecordProperty("worst_relative_error", w.str());
}

INSTANTIATE_TEST_SUITE_P(
    plan, GradientTest,
    ::testing::Values(GradCase{"paper_net_clip_squared", {5, 4, 12}, MotorInput::kClip, DistanceCost::kSquared, 0.05, 0.95},
                      GradCase{"paper_net_raw_linear", {5, 4, 12}, MotorInput::kRaw, DistanceCost::kLinear, -0.4, 1.4},
                      GradCase{"paper_net_squash_squared", {5, 4, 12}, MotorInput::kSquash, DistanceCost::kSquared, -0.4, 1.4},
                      GradCase{"generic_raw_squared", {3, 2, 5}, MotorInput::kRaw, DistanceCost::kSquared, -0.4, 1.4},
                      GradCase{"generic_clip_linear", {3, 2, 5}, MotorInput::kClip, DistanceCost::kLinear, 0.05, 0.95},
                      GradCase{"paper_net_goal_ignores_distance", {5, 4, 12}, MotorInput::kClip, DistanceCost::kSquared, 0.05, 0.95, 0.0},
                      GradCase{"paper_net_goal_half_distance", {5, 4, 12}, MotorInput::kClip, DistanceCost::kLinear, 0.05, 0.95, 0.5},
                      GradCase{"paper_net_goal_context", {5, 4, 12}, MotorInput::kClip, DistanceCost::kSquared, 0.05, 0.95, 1.0, 1.0},
                      GradCase{"generic_goal_context", {3, 2, 5}, MotorInput::kRaw, DistanceCost::kLinear, -0.4, 1.4, 0.5, 2.0}),
    [](const ::testing::TestParamInfo<GradCase>& p) { return std::string(p.param.name); });

// The cascade is rnn::lookahead: the same predictions for a binary and for a continuous program.
// E_g weighs the distance unit by goal_distance_weight: 0 leaves it out, 1 is eq. (4).
TEST(planCost, GoalDistanceWeightScalesOnlyThatUnit) {
  Rng rng(5);
  const rnn::Sizes sizes{5, 4, 12};
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.5, rng);
  const Problem problem = random_problem(sizes, rng);
  CostConfig cfg = cost_config_defaults();
  cfg.tau_max = 4;
  Eigen::VectorXd x(cfg.tau_max);
  x << 0.0, 1.0, 1.0, 0.0;
  CostFunction full(model, problem, cfg);
  const CostTerms t1 = full.cost(x, 3);
  cfg.goal_distance_weight = 0.0;
  CostFunction blind(model, problem, cfg);
  const CostTerms t0 = blind.cost(x, 3);
  full.forward(x);
  const double dl = full.predicted()(cfg.distance_unit, 2) - problem.goal(cfg.distance_unit);
  EXPECT_NEAR(t1.goal - t0.goal, 0.5 * dl * dl, 1e-12);
  EXPECT_GT(std::abs(dl), 1e-6);  // the check above is not vacuous
  EXPECT_DOUBLE_EQ(t1.distance, t0.distance);
}

// Beyond eq. (4): a goal context adds w_c / 2 |c_d - c_tau|^2 to E_g, with c_tau the cascade's
// own context after tau steps; without a weight (or a context) E_g is the paper's.
TEST(planCost, GoalContextAddsItsTermAtTau) {
  Rng rng(8);
  const rnn::Sizes sizes{5, 4, 12};
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.5, rng);
  Problem problem = random_problem(sizes, rng);
  problem.goal_context = Eigen::VectorXd::Constant(sizes.c, 0.3);
  CostConfig cfg = cost_config_defaults();
  cfg.tau_max = 4;
  Eigen::VectorXd x(cfg.tau_max);
  x << 1.0, 0.0, 1.0, 1.0;
  CostFunction paper(model, problem, cfg);  // weight 0: the context is carried, not used
  const CostTerms t0 = paper.cost(x, 3);
  cfg.goal_context_weight = 2.0;
  CostFunction with(model, problem, cfg);
  const CostTerms t1 = with.cost(x, 3);
  Eigen::VectorXd p = problem.p0;
  Eigen::VectorXd c = problem.c0;
  for (int n = 0; n < 3; ++n) {
    const rnn::StepOutput s = rnn::step(model, p, x(n), c);
    p = s.p;
    c = s.c;
  }
  const double term = 0.5 * 2.0 * (c - problem.goal_context).squaredNorm();
  EXPECT_GT(term, 1e-6);  // the check below is not vacuous
  EXPECT_NEAR(t1.goal - t0.goal, term, 1e-12);
  EXPECT_DOUBLE_EQ(t1.distance, t0.distance);
  // a context of the wrong size is refused, naming the field
  problem.goal_context = Eigen::VectorXd::Constant(sizes.c + 1, 0.3);
  expect_throw_naming([&] { CostFunction bad(model, problem, cfg); }, "goal_context");
  cfg.goal_context_weight = -1.0;
  expect_throw_naming([&] { validate(cfg); }, "goal_context_weight");
}

TEST(planCost, CascadeMatchesLookahead) {
  for (const rnn::Sizes sizes : {rnn::Sizes{5, 4, 12}, rnn::Sizes{3, 2, 6}}) {
    Rng rng(5);
    const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.0, rng);
    const Problem problem = random_problem(sizes, rng);
    CostConfig cfg = cost_config_defaults();
    cfg.distance_unit = 0;
    cfg.motor_input = MotorInput::kRaw;
    CostFunction cost(model, problem, cfg);
    Eigen::VectorXd x(cfg.tau_max);
    for (Eigen::Index n = 0; n < x.size(); ++n) x(n) = rng.uniform(-0.2, 1.2);
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) x = program_units(binarise(x, cfg.tau_max), cfg.tau_max);
      cost.forward(x);
      const rnn::Rollout r = rnn::lookahead(model, problem.p0, problem.c0, x);
      EXPECT_LT((cost.predicted() - r.p).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

// E_g, E_c and the criterion of every tau written out from the lookahead; the chosen tau is the
// criterion's argmin; the paper's rule adds mu E_m.
TEST(planCost, TermsAndTauSelection) {
  const rnn::Sizes sizes{5, 4, 12};
  Rng rng(8);
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 2.0, rng);
  const Problem problem = random_problem(sizes, rng);
  Eigen::VectorXd x(15);
  for (Eigen::Index n = 0; n < x.size(); ++n) x(n) = rng.uniform(0.0, 1.0);
  for (const TauRule rule : {TauRule::kGoalAndDistance, TauRule::kFullCost}) {
    for (const DistanceCost dc : {DistanceCost::kSquared, DistanceCost::kLinear}) {
      CostConfig cfg = cost_config_defaults();
      cfg.tau_rule = rule;
      cfg.distance = dc;
      CostFunction cost(model, problem, cfg);
      const int tau = cost.forward(x);
      const rnn::Rollout r = rnn::lookahead(model, problem.p0, problem.c0, x);
      double ec = 0.0;
      double em = 0.0;
      int argmin = 1;
      double best = 1e300;
      for (int t = 1; t <= 15; ++t) {
        const double d = r.p(3, t - 1);
        ec += dc == DistanceCost::kSquared ? 0.5 * d * d : d;
        em += detail::binarisation_energy(x(t - 1), cfg.temperature);
        const double eg = 0.5 * (problem.goal - r.p.col(t - 1)).squaredNorm();
        const double crit = cfg.eps * eg + cfg.gamma * ec + (rule == TauRule::kFullCost ? cfg.mu * em : 0.0);
        EXPECT_NEAR(cost.criterion()(t - 1), crit, 1e-12);
        const CostTerms terms = cost.terms(t);
        EXPECT_NEAR(terms.goal, eg, 1e-12);
        EXPECT_NEAR(terms.distance, ec, 1e-12);
        EXPECT_NEAR(terms.binarisation, em, 1e-12);
        EXPECT_NEAR(terms.total, cfg.eps * eg + cfg.gamma * ec + cfg.mu * em, 1e-12);
        if (crit < best - 1e-12) {
          best = crit;
          argmin = t;
        }
      }
      EXPECT_EQ(tau, argmin);
    }
  }
}

// A goal that is the model's own prediction k steps into a program: with gamma = 0 the chosen tau
// is k (E_g = 0 there); the paper's rule, with mu E_m of non-binary units, chooses a shorter tau.
TEST(planCost, TauFindsTheStepThatReachesTheGoal) {
  const rnn::Sizes sizes{5, 4, 12};
  Rng rng(21);
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 2.0, rng);
  Problem problem = random_problem(sizes, rng);
  const Eigen::VectorXd program = program_units("101100101101001", 15);
  const rnn::Rollout r = rnn::lookahead(model, problem.p0, problem.c0, program);
  CostConfig cfg = cost_config_defaults();
  cfg.gamma = 0.0;
  for (const int k : {1, 6, 11, 15}) {
    problem.goal = r.p.col(k - 1);
    CostFunction cost(model, problem, cfg);
    EXPECT_EQ(cost.forward(program), k);
    EXPECT_LT(cost.terms(k).goal, 1e-26);
  }
  problem.goal = r.p.col(10);
  Eigen::VectorXd soft = program;
  for (Eigen::Index n = 0; n < soft.size(); ++n) soft(n) = 0.5 * soft(n) + 0.25;  // 0.25 / 0.75
  cfg.tau_rule = TauRule::kFullCost;
  CostFunction paper(model, problem, cfg);
  EXPECT_LT(paper.forward(soft), 11);
}

// Ties go to the smallest tau.
TEST(planCost, TauTiesGoToTheShortest) {
  const rnn::Sizes sizes{3, 2, 4};
  // all weights 0: every prediction is sigma(0) = 0.5, so E_g is the same at every step
  const rnn::ForwardModel model(sizes, Eigen::VectorXd::Zero(rnn::param_layout(sizes).size));
  Problem problem{Eigen::VectorXd::Constant(3, 0.2), Eigen::VectorXd::Constant(2, 0.5), Eigen::VectorXd::Constant(3, 0.1),
                  Eigen::VectorXd()};
  CostConfig cfg = cost_config_defaults();
  cfg.distance_unit = 2;
  cfg.gamma = 0.0;
  CostFunction cost(model, problem, cfg);
  EXPECT_EQ(cost.forward(Eigen::VectorXd::Constant(15, 0.3)), 1);
}

// e_m(x) = -int_0^x [phi((u - 0.5)/T) - u] du against Simpson's rule; zero at 0 and 1.
TEST(planCost, BinarisationEnergyIsTheIntegral) {
  const double t = 0.05;
  EXPECT_EQ(detail::binarisation_energy(0.0, t), 0.0);
  EXPECT_NEAR(detail::binarisation_energy(1.0, t), 0.0, 1e-15);
  for (const double x : {-0.7, -0.1, 0.2, 0.45, 0.5, 0.55, 0.9, 1.3, 2.0}) {
    const int n = 20000;
    const double hh = x / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double u = i * hh;
      const double f = -(1.0 / (1.0 + std::exp(-(u - 0.5) / t)) - u);
      s += f * (i == 0 || i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
    }
    EXPECT_NEAR(detail::binarisation_energy(x, t), s * hh / 3.0, 1e-10) << x;
    EXPECT_GE(detail::binarisation_energy(x, t), 0.0);
  }
  // eq. (5): -mu dE_m/dx = mu (phi - x): the force of the paper's third term
  EXPECT_NEAR(detail::binarisation_gradient(0.3, t), 0.3 - 1.0 / (1.0 + std::exp(4.0)), 1e-15);
}

// The cascade's logistic against the formula; the SSE2 and scalar paths agree bit for bit.
TEST(planCost, LogisticIsAccurateAndConsistent) {
  double worst = 0.0;
  for (double z = -60.0; z <= 60.0; z += 0.00731) {
    const double exact = 1.0 / (1.0 + std::exp(-z));
    worst = std::max(worst, std::abs(detail::logistic_scalar(z) - exact) / exact);
    double pair[2] = {z, -z};
    detail::logistic_inplace(pair, 2);
    EXPECT_EQ(pair[0], detail::logistic_scalar(z));
    EXPECT_EQ(pair[1], detail::logistic_scalar(-z));
  }
  EXPECT_LT(worst, 2e-15);
  EXPECT_EQ(detail::logistic_scalar(0.0), 0.5);
  EXPECT_EQ(detail::logistic_scalar(1e4), 1.0);
  EXPECT_LT(detail::logistic_scalar(-1e4), 1e-300);
  EXPECT_GE(detail::logistic_scalar(-1e4), 0.0);
}

// score(): a binary program's terms at its own length (E_m = 0) and its lookahead.
TEST(planCost, ScoreIsTheBinaryProgramsCost) {
  const rnn::Sizes sizes{5, 4, 12};
  Rng rng(4);
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.0, rng);
  const Problem problem = random_problem(sizes, rng);
  CostFunction cost(model, problem, cost_config_defaults());
  const ProgramResult r = cost.score("0110");
  EXPECT_EQ(r.tau, 4);
  EXPECT_EQ(r.terms.binarisation, 0.0);
  const rnn::Rollout look = rnn::lookahead(model, problem.p0, problem.c0, program_units("0110", 4));
  EXPECT_LT((r.predicted - look.p).cwiseAbs().maxCoeff(), 1e-13);
  const CostTerms t = cost.cost(program_units("0110", 15), 4);
  EXPECT_NEAR(r.terms.goal, t.goal, 1e-14);
  EXPECT_NEAR(r.terms.distance, t.distance, 1e-14);
  EXPECT_NEAR(r.terms.total, 1.0 * t.goal + 0.05 * t.distance, 1e-14);
  // the best prefix of a longer program is one of its prefixes, scored the same way
  const ProgramResult b = cost.score_best_prefix("011010011");
  EXPECT_EQ(b.program, std::string("011010011").substr(0, static_cast<std::size_t>(b.tau)));
  EXPECT_NEAR(b.terms.total, cost.score(b.program).terms.total, 1e-14);
  for (int len = 1; len <= 9; ++len)
    EXPECT_GE(cost.score(std::string("011010011").substr(0, static_cast<std::size_t>(len))).terms.total,
              b.terms.total - 1e-14);
  EXPECT_EQ(binarise(Eigen::Vector3d(0.49, 0.5, 1.7), 3), "011");
}

TEST(planCost, BadInputThrowsNamingTheField) {
  const rnn::Sizes sizes{5, 4, 12};
  Rng rng(2);
  const rnn::ForwardModel model = rnn::ForwardModel::random(sizes, 1.0, rng);
  const Problem good = random_problem(sizes, rng);
  const CostConfig cfg = cost_config_defaults();
  Problem p = good;
  p.goal = Eigen::VectorXd::Constant(4, 0.5);
  expect_throw_naming([&] { CostFunction c(model, p, cfg); }, "goal");
  p = good;
  p.goal(2) = std::nan("");
  expect_throw_naming([&] { CostFunction c(model, p, cfg); }, "goal");
  p = good;
  p.p0 = Eigen::VectorXd::Constant(6, 0.5);
  expect_throw_naming([&] { CostFunction c(model, p, cfg); }, "p0");
  p = good;
  p.c0(0) = std::numeric_limits<double>::infinity();
  expect_throw_naming([&] { CostFunction c(model, p, cfg); }, "c0");
  CostConfig bad = cfg;
  bad.tau_max = 0;
  expect_throw_naming([&] { CostFunction c(model, good, bad); }, "tau_max");
  bad = cfg;
  bad.distance_unit = 5;
  expect_throw_naming([&] { CostFunction c(model, good, bad); }, "distance_unit");
  bad = cfg;
  bad.temperature = 0.0;
  expect_throw_naming([&] { CostFunction c(model, good, bad); }, "temperature");
  bad = cfg;
  bad.mu = std::nan("");
  expect_throw_naming([&] { CostFunction c(model, good, bad); }, "mu");
  bad = cfg;
  bad.gamma = -1.0;
  expect_throw_naming([&] { CostFunction c(model, good, bad); }, "gamma");
  CostFunction cost(model, good, cfg);
  expect_throw_naming([&] { cost.forward(Eigen::VectorXd::Zero(14)); }, "x");
  Eigen::VectorXd nan_x = Eigen::VectorXd::Zero(15);
  nan_x(3) = std::nan("");
  expect_throw_naming([&] { cost.forward(nan_x); }, "x");
  expect_throw_naming([&] { cost.score("0120"); }, "program");
  expect_throw_naming([&] { cost.score(""); }, "program");
  expect_throw_naming([&] { cost.score(std::string(16, '1')); }, "program");
  cost.forward(Eigen::VectorXd::Zero(15));
  expect_throw_naming([&] { cost.terms(16); }, "tau");
  expect_throw_naming([&] { cost.terms(0); }, "tau");
}

}  // namespace
}  // namespace situated::plan
