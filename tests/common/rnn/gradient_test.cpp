// loss_and_gradient() against central finite differences, in every mode, for every weight and
// every learned c0, on the generic kernel (P = 3, C = 2, H = 5) and on the fixed-size kernel of
// the paper's net (P = 5, C = 4, H = 12).
#include "fsm_env.hpp"

#include "situated/rnn/train.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace situated::rnn {
namespace {

struct Case {
  const char* name;
  TrainMode mode;
  Sizes sizes;
};

TrainConfig small_config(TrainMode mode) {
  TrainConfig cfg = train_config_defaults();
  cfg.mode = mode;
  cfg.window = 7;     // 40 samples: 5 windows of 7 and a short one of 5
  cfg.warmup = 3;     // kWarmupClosedLoop: 3 + 4 = 7 as well
  cfg.lookahead = 4;
  cfg.min_window = 4;
  cfg.init_scale = 1.0;  // larger than the default, so that every path carries some gradient
  cfg.seed = 3;
  return cfg;
}

// J with theta and c0 replaced by the entries of z = [theta; vec(c0)].
double loss_at(const TrainedModel& base, const Eigen::VectorXd& z, const Dataset& data,
               const TrainConfig& cfg, const Rng& rng) {
  const Eigen::Index n_theta = base.model.params().size();
  TrainedModel m{ForwardModel(base.model.sizes(), z.head(n_theta)), base.c0, base.windows};
  if (m.c0.size() > 0) m.c0.reshaped() = z.tail(z.size() - n_theta);
  Rng r = rng;  // the same random contexts in every evaluation
  return loss_and_gradient(m, data, cfg, r).loss;
}

class GradientTest : public ::testing::TestWithParam<Case> {};

TEST_P(GradientTest, MatchesCentralFiniteDifferences) {
  const Case& tc = GetParam();
  const TrainConfig cfg = small_config(tc.mode);
  const test::FsmEnv env = test::make_fsm(5, tc.sizes.p, 21);
  Rng walk_rng(4);
  const Dataset data = test::walk(env, 40, 0, walk_rng);
  TrainedModel model = initial_model(tc.sizes, data, cfg);
  ASSERT_EQ(model.windows.size(), 6u);
  EXPECT_EQ(model.windows.back().length, 5);
  Rng c0_rng(9);
  for (Eigen::Index i = 0; i < model.c0.size(); ++i) model.c0.data()[i] = c0_rng.uniform();

  const Rng rng(17);
  Rng r = rng;
  const LossGradient lg = loss_and_gradient(model, data, cfg, r);
  const Eigen::Index n_theta = param_layout(tc.sizes).size;
  const Eigen::Index n_c0 = tc.mode == TrainMode::kWarmupClosedLoop ? 0 : tc.sizes.c * 6;
  ASSERT_EQ(lg.gradient.size(), n_theta + n_c0);
  EXPECT_EQ(lg.predictions, 5 * 6 + 4);

  Eigen::VectorXd z(n_theta + n_c0);
  z.head(n_theta) = model.model.params();
  if (n_c0 > 0) z.tail(n_c0) = model.c0.reshaped();
  EXPECT_NEAR(loss_at(model, z, data, cfg, rng), lg.loss, 1e-12 * lg.loss);

  // Fourth-order central difference: (8 (J(+h) - J(-h)) - (J(+2h) - J(-2h))) / (12 h).
  const double h = 1e-4;
  double worst = 0.0;
  Eigen::Index worst_i = -1;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const auto at = [&](double d) {
      Eigen::VectorXd zz = z;
      zz(i) += d;
      return loss_at(model, zz, data, cfg, rng);
    };
    const double fd = (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h);
    const double g = lg.gradient(i);
    // relative error, with a floor of 1e-7 under the magnitudes (gradients of |g| < 1e-7 are
    // compared absolutely: the differences' rounding is ~1e-12 / h)
    const double rel = std::abs(g - fd) / std::max({std::abs(g), std::abs(fd), 1e-7});
    if (rel > worst) {
      worst = rel;
      worst_i = i;
    }
    EXPECT_LT(rel, 1e-5) << "entry " << i << (i < n_theta ? " (theta)" : " (c0)") << ": bptt " << g
                         << ", finite difference " << fd;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("[ %s ] %lld entries, worst relative error %.2e at %lld, |g| %.3e\n", tc.name,
              static_cast<long long>(z.size()), worst, static_cast<long long>(worst_i),
              lg.gradient.norm());
}

INSTANTIATE_TEST_SUITE_P(
    Modes, GradientTest,
    ::testing::Values(Case{"closed_free_c0_small", TrainMode::kClosedLoopFreeC0, Sizes{3, 2, 5}},
                      Case{"warmup_closed_small", TrainMode::kWarmupClosedLoop, Sizes{3, 2, 5}},
                      Case{"teacher_forced_small", TrainMode::kTeacherForced, Sizes{3, 2, 5}},
                      Case{"closed_free_c0_paper", TrainMode::kClosedLoopFreeC0, Sizes{5, 4, 12}},
                      Case{"warmup_closed_paper", TrainMode::kWarmupClosedLoop, Sizes{5, 4, 12}},
                      Case{"teacher_forced_paper", TrainMode::kTeacherForced, Sizes{5, 4, 12}}),
    [](const ::testing::TestParamInfo<Case>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace situated::rnn
