// The search dynamics: seeded determinism of the CSD trajectory, sampling at the stable phase,
// the record, steepest descent converging to a local minimum, the dynamics of the units past tau
// and of the gradient clip, the CSD finding the shortest program on a trained toy workspace, the
// d2 study, and bad configs.
#include "plan_test_util.hpp"
#include "toy_env.hpp"

#include "situated/plan/d2_study.hpp"
#include "situated/plan/detail/dynamics.hpp"
#include "situated/plan/search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <numeric>
#include <string>

namespace situated::plan {
namespace {

using test::expect_throw_naming;
using test::random_problem;
using test::scaled;

struct RandomTask {
  rnn::ForwardModel model;
  Problem problem;
};

RandomTask random_task(const rnn::Sizes& sizes, std::uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  rnn::ForwardModel model = rnn::ForwardModel::random(sizes, scale, rng);
  return RandomTask{std::move(model), random_problem(sizes, rng)};
}

TEST(planSearch, CsdTrajectoryIsSeededAndDeterministic) {
  const RandomTask t = random_task(rnn::sizes_defaults(), 3);
  CostFunction cost(t.model, t.problem, cost_config_defaults());
  CsdConfig cfg = csd_config_defaults();
  cfg.iterations = 1200;
  cfg.record_every = 1;
  const SearchResult a = run_csd(cost, cfg);
  const SearchResult b = run_csd(cost, cfg);
  ASSERT_EQ(a.record.x.cols(), 1200);
  EXPECT_TRUE(a.record.x == b.record.x);  // bit-identical
  EXPECT_TRUE(a.x == b.x);
  EXPECT_TRUE(a.velocity == b.velocity);
  EXPECT_EQ(a.record.tau, b.record.tau);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].iteration, b.samples[i].iteration);
    EXPECT_EQ(a.samples[i].continuous.total, b.samples[i].continuous.total);
    EXPECT_EQ(a.programs[static_cast<std::size_t>(a.samples[i].program)].result.program,
              b.programs[static_cast<std::size_t>(b.samples[i].program)].result.program);
  }
  // a fresh CostFunction gives the same trajectory
  CostFunction again(t.model, t.problem, cost_config_defaults());
  EXPECT_TRUE(run_csd(again, cfg).record.x == a.record.x);
  // the seed only draws x0: passing it explicitly is the same run
  EXPECT_TRUE(run_csd(cost, cfg, initial_motor_units(15, cfg.x_init_lo, cfg.x_init_hi, cfg.seed)).record.x ==
              a.record.x);
  cfg.seed = 2;
  const SearchResult c = run_csd(cost, cfg);
  EXPECT_FALSE(c.record.x.col(0) == a.record.x.col(0));
  EXPECT_FALSE(c.x == a.x);
}

// Section 5.3: omega = 2 pi / 400, one sample per cycle at omega t = pi / 2, i.e. t = 100 + 400 k.
TEST(planSearch, CsdSamplesAtTheStablePhase) {
  const RandomTask t = random_task(rnn::sizes_defaults(), 4);
  CostFunction cost(t.model, t.problem, cost_config_defaults());
  CsdConfig cfg = csd_config_defaults();
  cfg.iterations = 4000;
  cfg.record_every = 10;
  const SearchResult r = run_csd(cost, cfg);
  ASSERT_EQ(r.samples.size(), 10u);
  int counted = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const Sample& s = r.samples[k];
    EXPECT_EQ(s.iteration, 100 + 400 * static_cast<int>(k));
    EXPECT_NEAR(std::sin(cfg.omega * s.iteration), 1.0, 1e-12);
    ASSERT_GE(s.program, 0);
    const FoundProgram& f = r.programs[static_cast<std::size_t>(s.program)];
    EXPECT_EQ(static_cast<int>(f.result.program.size()), s.tau);
    // the sampled program is the record's x at that iteration binarised at 0.5
    EXPECT_EQ(f.result.program, binarise(r.record.x.col(s.iteration / 10), s.tau));
    EXPECT_EQ(r.record.tau[static_cast<std::size_t>(s.iteration / 10)], s.tau);
  }
  for (const FoundProgram& f : r.programs) counted += f.count;
  EXPECT_EQ(counted, 10);
  EXPECT_EQ(r.record.x.cols(), 400);
  EXPECT_EQ(r.record.iteration[7], 70);
  EXPECT_EQ(r.iterations, 4000);
  EXPECT_EQ(r.evaluations, 4000 + static_cast<long long>(r.programs.size()));
  // the best is the least-cost distinct program, and best_program() copies it with the counts
  for (const FoundProgram& f : r.programs)
    EXPECT_GE(f.result.terms.total, r.programs[static_cast<std::size_t>(r.best)].result.terms.total);
  const ProgramResult b = best_program(r);
  EXPECT_EQ(b.iterations, 4000);
  EXPECT_EQ(b.model_steps, r.model_steps);
  // a phase off the grid still gives one sample per cycle
  cfg.stable_phase = 1.0;
  EXPECT_EQ(run_csd(cost, cfg).samples.size(), 10u);
}

// eq. (6) on a small random model: the descent stops at a point where the gradient vanishes and
// every small move of a unit n < tau raises E at that tau.
TEST(planSearch, SdWithMomentumConvergesToALocalMinimum) {
  const RandomTask t = random_task(rnn::Sizes{3, 2, 5}, 9, 2.0);
  CostConfig cc = cost_config_defaults();
  cc.tau_max = 6;
  cc.distance_unit = 2;
  // smooth in x (with kClip a unit whose goal gradient points out of [0, 1] chatters at the edge)
  cc.motor_input = MotorInput::kRaw;
  CostFunction cost(t.model, t.problem, cc);
  SdConfig cfg = sd_config_defaults();
  cfg.iterations = 3000;
  cfg.record_every = 1;
  const SearchResult r = run_sd(cost, cfg);
  ASSERT_FALSE(r.diverged);
  const int tau = cost.forward(r.x);
  EXPECT_EQ(tau, r.record.tau.back());
  EXPECT_LT(r.velocity.cwiseAbs().maxCoeff(), 1e-10);
  Eigen::VectorXd g(6);
  cost.gradient(tau, g);
  EXPECT_LT(g.head(tau).cwiseAbs().maxCoeff(), 1e-8);
  const double e = cost.cost(r.x, tau).total;
  for (Eigen::Index n = 0; n < tau; ++n)
    for (const double d : {-1e-3, 1e-3}) {
      Eigen::VectorXd y = r.x;
      y(n) += d;
      EXPECT_GT(cost.cost(y, tau).total, e) << "unit " << n;
    }
  EXPECT_LT(e, r.record.terms.front().total);
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].iteration, 3000);
}

// The pitfall of section 4.3 with the paper's mu: the binarisation well (force up to ~6) dwarfs
// the goal gradient, so steepest descent from a binary program never flips a bit.
TEST(planSearch, SdNeverLeavesTheBinaryWell) {
  const RandomTask t = random_task(rnn::sizes_defaults(), 12);
  CostFunction cost(t.model, t.problem, cost_config_defaults());
  const std::string start = "010011010110010";
  Rng rng(1);
  Eigen::VectorXd x0 = program_units(start, 15);
  for (Eigen::Index n = 0; n < 15; ++n) x0(n) += rng.uniform(-0.1, 0.1);
  SdConfig cfg = sd_config_defaults();
  const SearchResult r = run_sd(cost, cfg, x0);
  EXPECT_EQ(binarise(r.x, 15), start);
  ASSERT_EQ(r.programs.size(), 1u);
  const ProgramResult& p = r.programs.front().result;
  EXPECT_EQ(p.program, start.substr(0, static_cast<std::size_t>(p.tau)));
}

// The units past tau (eq. 5: delta x_n = 0): under the CSD's resistance alone, negative damping
// (d0 sin + d1 < 0 always) drives them at the terminal speed |d0 sin + d1| / d2 forever; the
// binarisation force keeps them in a well; frozen ones stay put.
TEST(planSearch, UnitsPastTauUnderEachPolicy) {
  CsdConfig cfg = csd_config_defaults();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  for (const PastTau past : {PastTau::kNoForce, PastTau::kBinarise, PastTau::kFreeze}) {
    cfg.past_tau = past;
    Eigen::VectorXd x = Eigen::Vector3d(0.1, 0.9, 0.45);
    Eigen::VectorXd v = Eigen::Vector3d(0.001, -0.001, 0.0);
    for (int i = 0; i < 40000; ++i) detail::csd_step(cfg, 20.0, 0.05, i, 0, zero, x, v);
    if (past == PastTau::kNoForce) {
      EXPECT_GT(std::abs(x(0)), 100.0);
      EXPECT_GT(std::abs(x(1)), 100.0);
      EXPECT_EQ(x(2), 0.45);  // at rest with no force: stays
    } else if (past == PastTau::kBinarise) {
      EXPECT_LT(x.cwiseAbs().maxCoeff(), 2.0);
    } else {
      EXPECT_TRUE(x == Eigen::Vector3d(0.1, 0.9, 0.45));
      EXPECT_TRUE(v.isZero());
    }
  }
}

// Explicit Euler with the d2 x'|x'| term overshoots once |x'| > 2 m / (d2 dt): a large gradient
// (the goal gradient through a trained cascade reaches ~1,000) blows it up; clipped, it stays.
TEST(planSearch, GradientClipKeepsTheIntegrationStable) {
  CsdConfig cfg = csd_config_paper();
  const Eigen::VectorXd big = Eigen::VectorXd::Constant(2, 1000.0);
  for (const double clip : {0.0, 20.0}) {
    cfg.gradient_clip = clip;
    Eigen::VectorXd x = Eigen::Vector2d(0.0, 1.0);
    Eigen::VectorXd v = Eigen::Vector2d::Zero();
    for (int i = 0; i < 200; ++i) detail::csd_step(cfg, 20.0, 0.05, i, 2, big, x, v);
    if (clip == 0.0) {
      EXPECT_FALSE(v.allFinite() && v.cwiseAbs().maxCoeff() < 1e6);
    } else {
      EXPECT_LT(v.cwiseAbs().maxCoeff(), 0.2);
    }
  }
}

TEST(planSearch, StablePhaseCycle) {
  const CsdConfig cfg = csd_config_defaults();
  EXPECT_EQ(detail::stable_phase_cycle(cfg, 99.0), -1);
  EXPECT_EQ(detail::stable_phase_cycle(cfg, 100.0), 0);
  EXPECT_EQ(detail::stable_phase_cycle(cfg, 499.0), 0);
  EXPECT_EQ(detail::stable_phase_cycle(cfg, 500.0), 1);
  EXPECT_EQ(detail::stable_phase_cycle(cfg, 39700.0), 99);
}

// The planner on the 5-state toy workspace (toy_env.hpp), situated at state 0: the CSD's best
// sampled program reaches the goal, and for most seeds by a shortest route. On the hand-built
// model of the workspace in every build, on a model trained by rnn::train in Release.
class planToyWorkspace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    env_ = std::make_unique<test::ToyEnv>(test::make_toy_env());
    model_ = std::make_unique<rnn::ForwardModel>(test::hand_model(*env_));
  }
  static void TearDownTestSuite() {
    model_.reset();
    env_.reset();
  }

  // For each goal, CSD runs from seeds 1..5: every best program reaches the goal, at least 3 are
  // shortest.
  static void expect_shortest_programs(const rnn::ForwardModel& model, bool trained,
                                       std::initializer_list<int> goals, int iterations) {
    for (const int goal : goals) {
      const Problem pr = trained ? test::situated_problem(model, *env_, 0, goal, 7)
                                 : test::hand_problem(*env_, 0, goal);
      CostFunction cost(model, pr, cost_config_defaults());
      const int shortest = test::shortest_steps(*env_, 0, goal);
      int found = 0;
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        CsdConfig cfg = csd_config_defaults();
        cfg.iterations = iterations;
        cfg.seed = seed;
        const SearchResult r = run_csd(cost, cfg);
        ASSERT_FALSE(r.diverged);
        const ProgramResult b = best_program(r);
        const int reached = test::run_program(*env_, 0, b.program);
        EXPECT_EQ(reached, goal) << "goal " << goal << " seed " << seed << ": " << b.program;
        if (reached == goal && b.tau == shortest) ++found;
      }
      EXPECT_GE(found, 3) << "goal " << goal << ": " << found << " of 5 seeds found a shortest program";
    }
  }

  static std::unique_ptr<test::ToyEnv> env_;
  static std::unique_ptr<rnn::ForwardModel> model_;
};
std::unique_ptr<test::ToyEnv> planToyWorkspace::env_;
std::unique_ptr<rnn::ForwardModel> planToyWorkspace::model_;

TEST_F(planToyWorkspace, HandBuiltModelIsTheWorkspace) {
  CostFunction cost(*model_, test::hand_problem(*env_, 0, 3), cost_config_defaults());
  for (const std::string prog : {"0", "1", "10", "01", "110", "0101", "111111111111111"}) {
    const ProgramResult r = cost.score(prog);
    const int s = test::run_program(*env_, 0, prog);
    EXPECT_LT((r.predicted.rightCols(1) - env_->emission[static_cast<std::size_t>(s)]).cwiseAbs().maxCoeff(), 1e-3)
        << prog;
  }
  EXPECT_EQ(test::shortest_steps(*env_, 0, 3), 2);
  EXPECT_EQ(test::shortest_steps(*env_, 0, 4), 2);
}

TEST_F(planToyWorkspace, CsdFindsTheShortestProgram) {
  if (test::kOptimisedBuild) {
    expect_shortest_programs(*model_, false, {1, 2, 3, 4}, 10000);
  } else {
    expect_shortest_programs(*model_, false, {4}, 10000);
  }
}

TEST_F(planToyWorkspace, CsdFindsTheShortestProgramOnATrainedModel) {
  if (!test::kOptimisedBuild) GTEST_SKIP() << "rnn::train is too slow unoptimised; runs in Release";
  const rnn::ForwardModel trained = test::train_toy_model(*env_, 4000, 1);
  CostFunction cost(trained, test::situated_problem(trained, *env_, 0, 3, 7), cost_config_defaults());
  for (const std::string prog : {"0", "1", "10", "01", "110", "0101"}) {
    const ProgramResult r = cost.score(prog);
    const int s = test::run_program(*env_, 0, prog);
    EXPECT_LT((r.predicted.rightCols(1) - env_->emission[static_cast<std::size_t>(s)]).cwiseAbs().maxCoeff(), 0.05)
        << prog;
  }
  // 50 samples: with 25 (10,000 iterations) 2 of 5 seeds found "01" for goal 4 on this model
  expect_shortest_programs(trained, true, {3, 4}, 20000);
}

// Section 5.3 on the toy task: every d2 gives one sample per cycle; the diversity of the programs
// falls as d2 grows (Fig. 12).
TEST_F(planToyWorkspace, D2Study) {
  const Problem pr = test::hand_problem(*env_, 0, 3);
  CostFunction cost(*model_, pr, cost_config_defaults());
  D2StudyConfig study = d2_study_config_defaults();
  study.iterations = scaled(16000);
  const D2Study st = d2_study(cost, csd_config_defaults(), study);
  ASSERT_EQ(st.runs.size(), 9u);
  EXPECT_EQ(st.iterations, 9LL * study.iterations);
  const int per_run = study.iterations / 400;
  for (std::size_t k = 0; k < st.runs.size(); ++k) {
    const D2Run& run = st.runs[k];
    EXPECT_NEAR(run.d2, 2.2 + 0.4 * static_cast<double>(k), 1e-12);
    EXPECT_EQ(run.samples, per_run);
    EXPECT_EQ(run.distinct, static_cast<int>(run.programs.size()));
    EXPECT_EQ(static_cast<int>(run.sequence.size()), per_run);
    int counts = 0;
    for (const FoundProgram& f : run.programs) counts += f.count;
    EXPECT_EQ(counts, per_run);
    EXPECT_FALSE(run.diverged);
  }
  EXPECT_GT(st.runs.front().distinct, st.runs.back().distinct);
  EXPECT_EQ(st.runs.back().distinct, 1);  // section 5.3: at d2 = 5.4 no state transition
}

TEST(planSearch, BadConfigThrowsNamingTheField) {
  const RandomTask t = random_task(rnn::sizes_defaults(), 1);
  CostFunction cost(t.model, t.problem, cost_config_defaults());
  CsdConfig c = csd_config_defaults();
  c.m = 0.0;
  expect_throw_naming([&] { run_csd(cost, c); }, "CsdConfig.m");
  c = csd_config_defaults();
  c.omega = -1.0;
  expect_throw_naming([&] { run_csd(cost, c); }, "CsdConfig.omega");
  c = csd_config_defaults();
  c.dt = std::nan("");
  expect_throw_naming([&] { run_csd(cost, c); }, "CsdConfig.dt");
  c = csd_config_defaults();
  c.x_init_hi = 0.0;
  expect_throw_naming([&] { run_csd(cost, c); }, "x_init_hi");
  c = csd_config_defaults();
  expect_throw_naming([&] { run_csd(cost, c, Eigen::VectorXd::Zero(14)); }, "x0");
  SdConfig s = sd_config_defaults();
  s.alpha = 1.0;
  expect_throw_naming([&] { run_sd(cost, s); }, "SdConfig.alpha");
  s = sd_config_defaults();
  s.eta = 0.0;
  expect_throw_naming([&] { run_sd(cost, s); }, "SdConfig.eta");
  D2StudyConfig d = d2_study_config_defaults();
  d.d2_count = 0;
  expect_throw_naming([&] { d2_study(cost, csd_config_defaults(), d); }, "d2_count");
  c = csd_config_defaults();
  c.iterations = 50;  // before the first stable phase: no program
  const SearchResult none = run_csd(cost, c);
  EXPECT_TRUE(none.samples.empty());
  expect_throw_naming([&] { best_program(none); }, "no program");
}

}  // namespace
}  // namespace situated::plan
