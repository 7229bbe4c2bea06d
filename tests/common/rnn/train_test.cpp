// Training: windows, the kernel's J against the public rollouts, seeded determinism, learning a
// synthetic finite-state environment in modes 1 and 2, clipping.
#include "fsm_env.hpp"

#include "situated/rnn/evaluate.hpp"
#include "situated/rnn/train.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace situated::rnn {
namespace {

Dataset fsm_walk(int n, std::uint64_t walk_seed, int p = 5) {
  const test::FsmEnv env = test::make_fsm(6, p, 7);
  Rng rng(walk_seed);
  return test::walk(env, n, 0, rng);
}

TEST(RnnWindows, ConsecutiveAndTheShortOneKeptWhenLongEnough) {
  TrainConfig cfg = train_config_defaults();
  std::vector<Window> w = make_windows(193, cfg);  // 12 x 15 + 13
  ASSERT_EQ(w.size(), 13u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(w[i], (Window{static_cast<Eigen::Index>(15 * i), 15}));
  EXPECT_EQ(w.back(), (Window{180, 13}));
  cfg.min_window = 14;
  EXPECT_EQ(make_windows(193, cfg).size(), 12u);
  cfg.mode = TrainMode::kWarmupClosedLoop;  // 10 + 7 = 17: 11 x 17 + 6
  cfg.min_window = 5;
  EXPECT_EQ(window_length(cfg), 17);
  w = make_windows(193, cfg);
  ASSERT_EQ(w.size(), 12u);
  EXPECT_EQ(w.back(), (Window{187, 6}));
  cfg.min_window = 7;
  EXPECT_EQ(make_windows(193, cfg).size(), 11u);
  cfg.lookahead = 0;
  EXPECT_THROW(make_windows(193, cfg), std::invalid_argument);
  cfg.mode = TrainMode::kClosedLoopFreeC0;
  cfg.window = 1;
  EXPECT_THROW(make_windows(193, cfg), std::invalid_argument);
}

TEST(RnnWindows, OverlappingWithAStride) {
  TrainConfig cfg = train_config_defaults();
  cfg.stride = 4;
  const std::vector<Window> w = make_windows(40, cfg);  // starts 0, 4, ..., 24, then 25 (ends at 39)
  ASSERT_EQ(w.size(), 8u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(w[i], (Window{static_cast<Eigen::Index>(4 * i), 15}));
  EXPECT_EQ(w.back(), (Window{25, 15}));
  cfg.stride = 5;  // starts 0, 5, ..., 25: the last already ends at sample 39
  EXPECT_EQ(make_windows(40, cfg).back(), (Window{25, 15}));
  EXPECT_EQ(make_windows(40, cfg).size(), 6u);
  cfg.stride = 15;  // the window length: the paper's consecutive windows
  EXPECT_EQ(make_windows(40, cfg).size(), 3u);
  cfg.stride = -1;
  EXPECT_THROW(make_windows(40, cfg), std::invalid_argument);
}

// The kernel's J is eq. (3) over the public rollouts: lookahead (mode 1), open loop (mode 3),
// open loop then lookahead from a random context (mode 2), window by window.
TEST(RnnLoss, MatchesThePublicRollouts) {
  const Dataset data = fsm_walk(40, 3);
  for (const Sizes& sizes : {sizes_defaults(), Sizes{5, 2, 6}}) {
    for (const TrainMode mode :
         {TrainMode::kClosedLoopFreeC0, TrainMode::kWarmupClosedLoop, TrainMode::kTeacherForced}) {
      TrainConfig cfg = train_config_defaults();
      cfg.mode = mode;
      cfg.window = 9;
      cfg.warmup = 4;
      cfg.lookahead = 5;
      cfg.min_window = 4;
      cfg.init_scale = 1.0;
      TrainedModel m = initial_model(sizes, data, cfg);
      ASSERT_EQ(m.windows.size(), 5u);  // 4 x 9 + 4
      Rng c0_rng(8);
      for (Eigen::Index i = 0; i < m.c0.size(); ++i) m.c0.data()[i] = c0_rng.uniform();
      Rng rng(12);
      Rng rng_copy = rng;
      const LossGradient lg = loss_and_gradient(m, data, cfg, rng);
      double j = 0.0;
      Eigen::Index predictions = 0;
      for (std::size_t w = 0; w < m.windows.size(); ++w) {
        const Window& win = m.windows[w];
        const Eigen::Index k = win.length - 1;
        Eigen::MatrixXd predicted;
        if (mode == TrainMode::kClosedLoopFreeC0) {
          predicted = lookahead(m.model, data.p.col(win.start), m.c0.col(static_cast<Eigen::Index>(w)),
                                data.x.segment(win.start, k)).p;
        } else if (mode == TrainMode::kTeacherForced) {
          predicted = open_loop(m.model, data.p.middleCols(win.start, k), data.x.segment(win.start, k),
                                m.c0.col(static_cast<Eigen::Index>(w))).p;
        } else {
          Eigen::VectorXd c(sizes.c);
          for (Eigen::Index i = 0; i < sizes.c; ++i) c(i) = rng_copy.uniform();
          const Eigen::Index actual = std::min<Eigen::Index>(cfg.warmup, k);
          const Rollout open = open_loop(m.model, data.p.middleCols(win.start, actual - 1),
                                         data.x.segment(win.start, actual - 1), c);
          const Eigen::VectorXd c_start = actual > 1 ? Eigen::VectorXd(open.c.col(actual - 2)) : c;
          const Rollout closed = lookahead(m.model, data.p.col(win.start + actual - 1), c_start,
                                           data.x.segment(win.start + actual - 1, k - actual + 1));
          predicted.resize(sizes.p, k);
          predicted << open.p, closed.p;
        }
        j += 0.5 * (predicted - data.p.middleCols(win.start + 1, k)).squaredNorm();
        predictions += k;
      }
      EXPECT_NEAR(lg.loss, j, 1e-12 * j) << "mode " << static_cast<int>(mode);
      EXPECT_EQ(lg.predictions, predictions);
    }
  }
}

TEST(RnnLoss, RejectsInconsistentState) {
  const Dataset data = fsm_walk(40, 3);
  TrainConfig cfg = train_config_defaults();
  TrainedModel m = initial_model(sizes_defaults(), data, cfg);
  Rng rng(1);
  m.c0 = Eigen::MatrixXd::Zero(4, 2);  // 3 windows
  EXPECT_THROW(loss_and_gradient(m, data, cfg, rng), std::invalid_argument);
  Dataset bad = data;
  bad.x.resize(10);
  EXPECT_THROW(train(bad, sizes_defaults(), cfg), std::invalid_argument);
  cfg.momentum = 1.0;
  EXPECT_THROW(train(data, sizes_defaults(), cfg), std::invalid_argument);
}

TEST(RnnTrain, SameSeedSameWeightsBitForBit) {
  const Dataset data = fsm_walk(100, 5);
  for (const TrainMode mode : {TrainMode::kClosedLoopFreeC0, TrainMode::kWarmupClosedLoop}) {
    for (const Sizes& sizes : {sizes_defaults(), Sizes{3, 2, 5}}) {
      TrainConfig cfg = train_config_defaults();
      cfg.mode = mode;
      cfg.iterations = 200;
      const Dataset d = sizes.p == 5 ? data : fsm_walk(100, 5, 3);
      const TrainResult a = train(d, sizes, cfg);
      const TrainResult b = train(d, sizes, cfg);
      cfg.seed = 2;
      const TrainResult c = train(d, sizes, cfg);
      EXPECT_EQ(a.trained.model.params(), b.trained.model.params());
      EXPECT_EQ(a.trained.c0, b.trained.c0);
      EXPECT_EQ(a.loss, b.loss);
      EXPECT_NE(a.trained.model.params(), c.trained.model.params());
      EXPECT_NE(a.loss, c.loss);
    }
  }
}

TEST(RnnTrain, HistoryProgressAndContinuation) {
  const Dataset data = fsm_walk(100, 5);
  TrainConfig cfg = train_config_defaults();
  cfg.iterations = 250;
  cfg.report_every = 100;
  std::vector<int> calls;
  const TrainResult r = train(data, sizes_defaults(), cfg, [&](int it, double loss) {
    calls.push_back(it);
    EXPECT_TRUE(std::isfinite(loss));
  });
  EXPECT_EQ(calls, (std::vector<int>{0, 100, 200}));
  ASSERT_EQ(r.history.size(), 4u);  // 0, 100, 200 and the final state
  EXPECT_EQ(r.history.back().iteration, 250);
  EXPECT_EQ(r.history.back().loss, r.loss);
  EXPECT_EQ(r.iterations, 250);
  EXPECT_FALSE(r.diverged);
  const Eigen::Index predictions = 6 * 14 + 9;  // 6 x 15 + 10
  EXPECT_NEAR(r.mse_per_output_unit, 2.0 * r.loss / (static_cast<double>(predictions) * 5), 1e-15);
  EXPECT_EQ(r.trained.c0.cols(), 7);
  EXPECT_EQ(r.trained.windows.size(), 7u);

  // The final J is what loss_and_gradient() says of the returned state (float vs double).
  Rng rng(1);
  EXPECT_NEAR(loss_and_gradient(r.trained, data, cfg, rng).loss, r.loss, 1e-4 * r.loss);

  // 250 more from there continue downhill rather than starting over.
  const TrainResult more = train(r.trained, data, cfg);
  EXPECT_NEAR(more.history.front().loss, r.loss, 1e-4 * r.loss);
  EXPECT_LT(more.loss, r.loss);
}

TEST(RnnTrain, FloatAndDoubleAgree) {
  const Dataset data = fsm_walk(100, 5);
  TrainConfig cfg = train_config_defaults();
  cfg.iterations = 100;
  const TrainResult f = train(data, sizes_defaults(), cfg);
  cfg.precision = Precision::kDouble;
  const TrainResult d = train(data, sizes_defaults(), cfg);
  EXPECT_LT((f.trained.model.params() - d.trained.model.params()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_NEAR(f.loss, d.loss, 1e-3 * d.loss);
}

TEST(RnnTrain, ClippingKeepsAHugeLearningRateFinite) {
  const Dataset data = fsm_walk(193, 5);
  TrainConfig cfg = train_config_defaults();
  cfg.iterations = 300;
  cfg.learning_rate = 1e4;
  cfg.clip_norm = 1.0;
  for (const TrainMode mode : {TrainMode::kClosedLoopFreeC0, TrainMode::kWarmupClosedLoop}) {
    cfg.mode = mode;
    const TrainResult r = train(data, sizes_defaults(), cfg);
    EXPECT_FALSE(r.diverged);
    EXPECT_EQ(r.iterations, 300);
    EXPECT_TRUE(std::isfinite(r.loss));
    EXPECT_TRUE(r.trained.model.params().allFinite());
    for (const TrainRecord& h : r.history) EXPECT_TRUE(std::isfinite(h.loss));
  }
}

TEST(RnnTrain, WeightDecayShrinksTheWeights) {
  const Dataset data = fsm_walk(100, 5);
  TrainConfig cfg = train_config_defaults();
  cfg.iterations = 400;
  const TrainResult plain = train(data, sizes_defaults(), cfg);
  cfg.weight_decay = 0.05;
  const TrainResult decayed = train(data, sizes_defaults(), cfg);
  const TrainResult again = train(data, sizes_defaults(), cfg);
  EXPECT_LT(decayed.trained.model.params().norm(), 0.9 * plain.trained.model.params().norm());
  EXPECT_EQ(decayed.trained.model.params(), again.trained.model.params());
  // J reported is eq. (3) alone, without the penalty.
  Rng rng(1);
  EXPECT_NEAR(loss_and_gradient(decayed.trained, data, cfg, rng).loss, decayed.loss, 1e-4 * decayed.loss);
  cfg.weight_decay = -1.0;
  EXPECT_THROW(train(data, sizes_defaults(), cfg), std::invalid_argument);
}

TEST(RnnTrain, InputNoiseIsSeededAndTheFinalLossIsOnCleanInputs) {
  const Dataset data = fsm_walk(100, 5);
  TrainConfig cfg = train_config_defaults();
  cfg.iterations = 300;
  const TrainResult plain = train(data, sizes_defaults(), cfg);
  for (const TrainMode mode : {TrainMode::kClosedLoopFreeC0, TrainMode::kTeacherForced}) {
    cfg.mode = mode;
    cfg.input_noise = 0.05;
    const TrainResult a = train(data, sizes_defaults(), cfg);
    const TrainResult b = train(data, sizes_defaults(), cfg);
    EXPECT_EQ(a.trained.model.params(), b.trained.model.params());
    if (mode == TrainMode::kClosedLoopFreeC0) {
      EXPECT_NE(a.trained.model.params(), plain.trained.model.params());
    }
    // The final J is on the data as recorded: what loss_and_gradient() says of the result.
    Rng rng(1);
    EXPECT_NEAR(loss_and_gradient(a.trained, data, cfg, rng).loss, a.loss, 1e-4 * a.loss);
  }
  cfg.input_noise = NAN;
  EXPECT_THROW(train(data, sizes_defaults(), cfg), std::invalid_argument);
}

// 6-state environment, ~200 steps of random walk; held-out walks test lookahead after
// entrainment (10 samples of open loop, then 7 steps closed loop, as the paper's section 5.1).
struct LearningCase {
  TrainMode mode;
  int iterations;
  bool adam = false;
  int stride = 0;
  double learning_rate = 0.1;
};

class RnnLearning : public ::testing::TestWithParam<LearningCase> {};

TEST_P(RnnLearning, ReducesTheLossAndLooksAhead) {
  const test::FsmEnv env = test::make_fsm(6, 5, 7);
  Rng walk_rng(11);
  const Dataset data = test::walk(env, 193, 0, walk_rng);
  TrainConfig cfg = train_config_defaults();
  cfg.mode = GetParam().mode;
  cfg.iterations = GetParam().iterations;
  cfg.adam = GetParam().adam;
  cfg.stride = GetParam().stride;
  cfg.learning_rate = GetParam().learning_rate;
  const TrainResult r = train(data, sizes_defaults(), cfg);
  const double j0 = r.history.front().loss;
  EXPECT_LT(r.loss, j0 / 50.0) << "J from " << j0 << " to " << r.loss;
  EXPECT_LT(r.mse_per_output_unit, 0.01);  // the paper's criterion

  double lookahead_mse = 0.0, mean_mse = 0.0;
  const int trials = 10;
  for (int t = 0; t < trials; ++t) {
    const int start = static_cast<int>(walk_rng.below(6));
    const Dataset held_out = test::walk(env, 17, start, walk_rng);
    lookahead_mse += lookahead_trial(r.trained.model, held_out, 0, 10, 7,
                                     Eigen::VectorXd::Constant(4, 0.5)).mse / trials;
    mean_mse += test::mean_predictor_mse(data, held_out) / trials;
  }
  std::printf("mode %d: J %.4f -> %.5f, mse/unit %.5f, held-out 7-step lookahead %.5f, mean predictor %.5f\n",
              static_cast<int>(cfg.mode), j0, r.loss, r.mse_per_output_unit, lookahead_mse, mean_mse);
  EXPECT_LT(lookahead_mse, 0.2 * mean_mse);
}

INSTANTIATE_TEST_SUITE_P(Modes, RnnLearning,
                         ::testing::Values(LearningCase{TrainMode::kClosedLoopFreeC0, 3000},
                                           LearningCase{TrainMode::kWarmupClosedLoop, 3000},
                                           LearningCase{TrainMode::kWarmupClosedLoop, 3000, true, 0, 0.01},
                                           LearningCase{TrainMode::kWarmupClosedLoop, 1000, true, 3, 0.01}));

}  // namespace
}  // namespace situated::rnn
