#include "situated/situator/situator.hpp"

#include <gtest/gtest.h>

namespace sit = situated::situator;
namespace rnn = situated::rnn;

namespace {
rnn::ForwardModel model() { return rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 11); }

// A sensory sequence the model itself generates from context c0 in open loop: feeding it back
// to a situator started at the same c0 gives perfect predictions.
struct Sequence {
  std::vector<Eigen::VectorXd> p;
  std::vector<double> x;
};
Sequence generate(const rnn::ForwardModel& m, const Eigen::VectorXd& c0, int n) {
  Sequence s;
  Eigen::VectorXd p = Eigen::VectorXd::Constant(m.sizes().p, 0.5);
  Eigen::VectorXd c = c0;
  for (int k = 0; k < n; ++k) {
    const double x = (k % 3 == 1) ? 1.0 : 0.0;
    s.p.push_back(p);
    s.x.push_back(x);
    rnn::StepOutput o = rnn::step(m, p, x, c);
    p = o.p;
    c = o.c;
  }
  return s;
}
}  // namespace

TEST(Situator, SituatedAfterTwoGoodPredictionsInARow) {
  sit::Situator s(model(), sit::default_situator_config());
  const Sequence seq = generate(s.model(), s.context(), 6);
  sit::Observation o = s.observe(seq.p[0], seq.x[0]);
  EXPECT_FALSE(o.predicted.has_value());
  EXPECT_FALSE(o.situated);
  o = s.observe(seq.p[1], seq.x[1]);
  ASSERT_TRUE(o.predicted.has_value());
  EXPECT_LT(o.error.maxCoeff(), 1e-12);
  EXPECT_FALSE(o.situated);  // one good prediction
  o = s.observe(seq.p[2], seq.x[2]);
  EXPECT_TRUE(o.situated);   // two in succession
  EXPECT_EQ(o.steps, 3);
}

TEST(Situator, LosesAndRegainsItsSituationByItself) {
  sit::Situator s(model(), sit::default_situator_config());
  const Sequence seq = generate(s.model(), s.context(), 12);
  for (int k = 0; k < 4; ++k) s.observe(seq.p[static_cast<size_t>(k)], seq.x[static_cast<size_t>(k)]);
  ASSERT_TRUE(s.situated());
  // A disturbance: a sensory input far from the prediction.
  const Eigen::VectorXd wrong = Eigen::VectorXd::Constant(5, 0.95) - seq.p[4];
  sit::Observation o = s.observe(wrong, seq.x[4]);
  EXPECT_FALSE(o.situated);
  EXPECT_GE(o.error.maxCoeff(), 0.15);
  EXPECT_EQ(o.steps, 1);
  // Feeding the model's own continuation from the disturbed state (a regular sensory flow
  // again) situates it within two steps.
  const rnn::Rollout r = s.lookahead({seq.x[4], seq.x[5], seq.x[6]});
  o = s.observe(r.p.col(0), seq.x[5]);
  EXPECT_LT(o.error.maxCoeff(), 1e-12);
  o = s.observe(r.p.col(1), seq.x[6]);
  EXPECT_TRUE(o.situated);
}

TEST(Situator, LookaheadMatchesTheModelFromTheCurrentState) {
  sit::Situator s(model(), sit::default_situator_config());
  const Sequence seq = generate(s.model(), s.context(), 5);
  for (int k = 0; k < 5; ++k) s.observe(seq.p[static_cast<size_t>(k)], seq.x[static_cast<size_t>(k)]);
  const std::vector<double> program{1, 1, 0, 0, 1, 1, 1};
  const rnn::Rollout a = s.lookahead(program);
  const Eigen::Map<const Eigen::VectorXd> x(program.data(), 7);
  const rnn::Rollout b = rnn::lookahead(s.model(), seq.p[4], s.context(), x);
  ASSERT_EQ(a.p.cols(), 7);
  EXPECT_TRUE(a.p.isApprox(b.p));
  EXPECT_TRUE(a.c.isApprox(b.c));
}

TEST(Situator, DifferentSeedsStartFromDifferentContexts) {
  auto cfg = sit::default_situator_config();
  sit::Situator a(model(), cfg);
  cfg.seed = 2;
  sit::Situator b(model(), cfg);
  EXPECT_FALSE(a.context().isApprox(b.context()));
  sit::Situator a2(model(), sit::default_situator_config());
  EXPECT_TRUE(a.context().isApprox(a2.context()));
}

TEST(Situator, RejectsWrongSizesAndBadConfig) {
  sit::Situator s(model(), sit::default_situator_config());
  EXPECT_THROW(s.observe(Eigen::VectorXd::Zero(3), 0.0), std::invalid_argument);
  EXPECT_THROW(s.lookahead({1.0}), std::logic_error);
  auto cfg = sit::default_situator_config();
  cfg.successes = 0;
  EXPECT_THROW(sit::Situator(model(), cfg), std::invalid_argument);
}

namespace {
// The k-th context a situator seeded with `seed` draws (k = 0: the one it starts from).
Eigen::VectorXd drawn_context(uint64_t seed, int k, Eigen::Index units) {
  situated::Rng rng(seed);
  Eigen::VectorXd c(units);
  for (int j = 0; j <= k; ++j)
    for (Eigen::Index i = 0; i < units; ++i) c[i] = rng.uniform(0.0, 1.0);
  return c;
}
}  // namespace

// With several hypotheses, the context that explains the inputs is the situation though the
// one carried from the start does not: the travel here is the model's own from the second draw,
// and the threshold so tight that only its own context predicts it.
TEST(Situator, AnotherHypothesisCanBeTheSituation) {
  auto cfg = sit::default_situator_config();
  cfg.threshold = 1e-9;
  sit::Situator single(model(), cfg);
  cfg.hypotheses = 2;
  sit::Situator s(model(), cfg);
  EXPECT_EQ(s.followed(), 2u);
  const Eigen::VectorXd second = drawn_context(cfg.seed, 1, s.model().sizes().c);
  const Sequence seq = generate(s.model(), second, 6);
  sit::Observation o, one;
  for (int k = 0; k < 3; ++k) {
    o = s.observe(seq.p[static_cast<size_t>(k)], seq.x[static_cast<size_t>(k)]);
    one = single.observe(seq.p[static_cast<size_t>(k)], seq.x[static_cast<size_t>(k)]);
  }
  EXPECT_FALSE(one.situated) << "the first draw alone must not explain this travel, or the test shows nothing";
  EXPECT_TRUE(o.situated);
  EXPECT_EQ(o.steps, 3);
  EXPECT_EQ(s.followed(), 1u);  // the others dropped
  // Its context is the travel's: the lookahead continues the travel exactly.
  const rnn::Rollout r = s.lookahead({seq.x[2], seq.x[3]});
  EXPECT_LT((r.p.col(0) - seq.p[3]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.p.col(1) - seq.p[4]).cwiseAbs().maxCoeff(), 1e-12);
}

// Losing the situation brings fresh contexts beside the carried one; the reported prediction
// is the carried one's until another has predicted better.
TEST(Situator, LosingTheSituationAddsFreshHypotheses) {
  auto cfg = sit::default_situator_config();
  cfg.hypotheses = 3;
  sit::Situator s(model(), cfg);
  const Sequence seq = generate(s.model(), s.context(), 8);
  for (int k = 0; k < 4; ++k) s.observe(seq.p[static_cast<size_t>(k)], seq.x[static_cast<size_t>(k)]);
  ASSERT_TRUE(s.situated());
  EXPECT_EQ(s.followed(), 1u);
  const Eigen::VectorXd carried_prediction = s.lookahead({seq.x[3]}).p.col(0);  // p-hat_4
  const Eigen::VectorXd wrong = Eigen::VectorXd::Constant(5, 0.95) - seq.p[4];
  const sit::Observation o = s.observe(wrong, seq.x[4]);
  EXPECT_FALSE(o.situated);
  EXPECT_EQ(o.steps, 1);
  EXPECT_EQ(s.followed(), 3u);
  ASSERT_TRUE(o.predicted.has_value());
  EXPECT_LT((*o.predicted - carried_prediction).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Situator, OneHypothesisIsThePapersSituator) {
  auto cfg = sit::default_situator_config();
  EXPECT_EQ(cfg.hypotheses, 1);
  cfg.hypotheses = 0;
  EXPECT_THROW(sit::Situator(model(), cfg), std::invalid_argument);
}
