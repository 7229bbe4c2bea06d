// The forward model: parameter layout, one step against eq. (2) written out, batches, the closed
// loop of lookahead and the open loop of situating.
#include "situated/rnn/evaluate.hpp"
#include "situated/rnn/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace situated::rnn {
namespace {

Eigen::VectorXd sigmoid(const Eigen::VectorXd& a) {
  Eigen::VectorXd y(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) y(i) = 1.0 / (1.0 + std::exp(-a(i)));
  return y;
}

Eigen::VectorXd random_vector(Eigen::Index n, Rng& rng) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = rng.uniform();
  return v;
}

TEST(RnnModel, PaperSizesAndLayout) {
  const Sizes s = sizes_defaults();
  EXPECT_EQ(s.p, 5);
  EXPECT_EQ(s.c, 4);
  EXPECT_EQ(s.hidden, 12);
  EXPECT_EQ(input_units(s), 10);   // 10-12-9
  EXPECT_EQ(output_units(s), 9);
  const ParamLayout l = param_layout(s);
  EXPECT_EQ(l.w1, 0);
  EXPECT_EQ(l.b1, 120);
  EXPECT_EQ(l.w2, 132);
  EXPECT_EQ(l.b2, 240);
  EXPECT_EQ(l.size, 249);
}

TEST(RnnModel, ViewsShareTheFlatVector) {
  const Sizes s{3, 2, 5};
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(param_layout(s).size, 0.0, 1.0);
  ParamViews v = param_views(theta, s);
  EXPECT_EQ(v.w1.rows(), 5);
  EXPECT_EQ(v.w1.cols(), 6);
  EXPECT_EQ(v.w2.rows(), 5);
  EXPECT_EQ(v.w2.cols(), 5);
  v.w1(1, 2) = 42.0;  // column-major: index 2 * 5 + 1
  EXPECT_EQ(theta(11), 42.0);
  v.b2(4) = -1.0;
  EXPECT_EQ(theta(theta.size() - 1), -1.0);
  const ForwardModel m(s, theta);
  EXPECT_EQ(m.w1()(1, 2), 42.0);
  EXPECT_EQ(m.b1()(0), theta(30));
  EXPECT_EQ(m.w2()(0, 0), theta(35));
  Eigen::VectorXd short_theta(3);
  EXPECT_THROW(param_views(short_theta, s), std::invalid_argument);
}

TEST(RnnModel, RejectsBadSizes) {
  EXPECT_THROW(ForwardModel(Sizes{0, 2, 5}, Eigen::VectorXd()), std::invalid_argument);
  EXPECT_THROW(ForwardModel(Sizes{3, 2, 5}, Eigen::VectorXd::Zero(7)), std::invalid_argument);
  const ForwardModel m = ForwardModel::random(Sizes{3, 2, 5}, 0.5, 1);
  EXPECT_THROW(step(m, Eigen::VectorXd::Zero(4), 0.0, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(step(m, Eigen::VectorXd::Zero(3), 0.0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(RnnModel, RandomInitIsSeededAndBounded) {
  const Sizes s = sizes_defaults();
  const ForwardModel a = ForwardModel::random(s, 0.3, 5);
  const ForwardModel b = ForwardModel::random(s, 0.3, 5);
  const ForwardModel c = ForwardModel::random(s, 0.3, 6);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_NE(a.params(), c.params());
  EXPECT_LE(a.params().cwiseAbs().maxCoeff(), 0.3);
  EXPECT_GT(a.params().cwiseAbs().maxCoeff(), 0.25);
}

// eq. (2) written out with the views: one step for several sizes.
TEST(RnnModel, StepIsEquationTwo) {
  for (const Sizes& s : {sizes_defaults(), Sizes{3, 2, 5}, Sizes{1, 1, 1}, Sizes{7, 6, 20}}) {
    Rng rng(3);
    const ForwardModel m = ForwardModel::random(s, 1.0, rng);
    const Eigen::VectorXd p = random_vector(s.p, rng);
    const Eigen::VectorXd c = random_vector(s.c, rng);
    for (const double x : {0.0, 1.0}) {
      Eigen::VectorXd in(input_units(s));
      in << p, x, c;
      const Eigen::VectorXd h = sigmoid(m.w1() * in + m.b1());
      const Eigen::VectorXd out = sigmoid(m.w2() * h + m.b2());
      const StepOutput o = step(m, p, x, c);
      ASSERT_EQ(o.p.size(), s.p);
      ASSERT_EQ(o.c.size(), s.c);
      EXPECT_LT((o.p - out.head(s.p)).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((o.c - out.tail(s.c)).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

TEST(RnnModel, BatchColumnsAreIndependentSteps) {
  const Sizes s{3, 2, 5};
  Rng rng(4);
  const ForwardModel m = ForwardModel::random(s, 1.0, rng);
  const int nb = 6;
  Eigen::MatrixXd p(s.p, nb), c(s.c, nb), pn(s.p, nb), cn(s.c, nb);
  Eigen::VectorXd x(nb);
  for (int b = 0; b < nb; ++b) {
    p.col(b) = random_vector(s.p, rng);
    c.col(b) = random_vector(s.c, rng);
    x(b) = b % 2;
  }
  step_batch(m, p, x, c, pn, cn);
  for (int b = 0; b < nb; ++b) {
    const StepOutput o = step(m, p.col(b), x(b), c.col(b));
    EXPECT_LT((pn.col(b) - o.p).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((cn.col(b) - o.c).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(RnnModel, LookaheadFeedsPredictionsBack) {
  const Sizes s = sizes_defaults();
  Rng rng(5);
  const ForwardModel m = ForwardModel::random(s, 1.0, rng);
  const Eigen::VectorXd p0 = random_vector(s.p, rng);
  const Eigen::VectorXd c0 = random_vector(s.c, rng);
  Eigen::VectorXd program(7);
  program << 1, 1, 0, 0, 1, 1, 1;  // the paper's example motor program 1100111
  const Rollout r = lookahead(m, p0, c0, program);
  ASSERT_EQ(r.p.cols(), 7);
  ASSERT_EQ(r.c.cols(), 7);
  Eigen::VectorXd p = p0, c = c0;
  for (int n = 0; n < 7; ++n) {
    const StepOutput o = step(m, p, program(n), c);
    EXPECT_LT((r.p.col(n) - o.p).cwiseAbs().maxCoeff(), 1e-15) << n;
    EXPECT_LT((r.c.col(n) - o.c).cwiseAbs().maxCoeff(), 1e-15) << n;
    p = o.p;  // closed loop
    c = o.c;
  }
  // Several programs at once.
  Eigen::MatrixXd programs(7, 3);
  programs.col(0) = program;
  programs.col(1).setZero();
  programs.col(2).setOnes();
  const Eigen::MatrixXd p0s = p0.replicate(1, 3), c0s = c0.replicate(1, 3);
  const BatchRollout br = lookahead_batch(m, p0s, c0s, programs);
  EXPECT_EQ(br.batch, 3);
  for (int b = 0; b < 3; ++b) {
    const Rollout one = lookahead(m, p0, c0, programs.col(b));
    for (int n = 0; n < 7; ++n) {
      EXPECT_LT((br.p.col(n * 3 + b) - one.p.col(n)).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((br.c.col(n * 3 + b) - one.c.col(n)).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(RnnModel, OpenLoopTakesTheActualInputs) {
  const Sizes s{3, 2, 5};
  Rng rng(6);
  const ForwardModel m = ForwardModel::random(s, 1.0, rng);
  const int n = 9;
  Dataset d{Eigen::MatrixXd(s.p, n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    d.p.col(i) = random_vector(s.p, rng);
    d.x(i) = i % 3 == 0;
  }
  const Eigen::VectorXd c0 = random_vector(s.c, rng);
  const Rollout r = open_loop(m, d.p, d.x, c0);
  Eigen::VectorXd c = c0;
  for (int i = 0; i < n; ++i) {
    const StepOutput o = step(m, d.p.col(i), d.x(i), c);  // actual p_i, context carried
    EXPECT_LT((r.p.col(i) - o.p).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((r.c.col(i) - o.c).cwiseAbs().maxCoeff(), 1e-15);
    c = o.c;
  }

  // One-step MSE: predictions p-hat_{i+1} against p_{i+1}, after `skip`.
  const Rollout r8 = open_loop(m, d.p.leftCols(n - 1), d.x.head(n - 1), c0);
  EXPECT_NEAR(one_step_mse(m, d, c0, 2),
              mse_per_unit(r8.p.rightCols(n - 3), d.p.rightCols(n - 3)), 1e-15);

  // The lookahead trial: open loop over the warmup, closed loop from its last sample.
  const LookaheadTrial t = lookahead_trial(m, d, 1, 4, 3, c0);
  const Rollout entrain = open_loop(m, d.p.middleCols(1, 3), d.x.segment(1, 3), c0);
  const Rollout ahead = lookahead(m, d.p.col(4), entrain.c.col(2), d.x.segment(4, 3));
  EXPECT_EQ(t.lookahead.p, ahead.p);
  EXPECT_EQ(t.actual, d.p.middleCols(5, 3));
  EXPECT_NEAR(t.mse, mse_per_unit(ahead.p, d.p.middleCols(5, 3)), 1e-15);
  EXPECT_THROW(lookahead_trial(m, d, 3, 4, 3, c0), std::invalid_argument);  // 3 + 4 + 3 > 9
}

TEST(RnnEvaluate, MeanSquareErrorPerUnit) {
  Eigen::MatrixXd a(2, 2), b(2, 2);
  a << 0.0, 1.0, 0.5, 0.5;
  b << 0.0, 0.0, 0.0, 1.0;
  EXPECT_DOUBLE_EQ(mse_per_unit(a, b), (1.0 + 0.25 + 0.25) / 4.0);
  const Eigen::VectorXd per = mse_per_column(a, b);
  EXPECT_DOUBLE_EQ(per(0), 0.125);
  EXPECT_DOUBLE_EQ(per(1), 0.625);
  EXPECT_THROW(mse_per_unit(a, Eigen::MatrixXd(2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace situated::rnn
