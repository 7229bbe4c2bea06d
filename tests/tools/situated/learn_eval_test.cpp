// The scoring of `situated experiment learn`: MSPE, the situating rule and the two baselines.
#include <gtest/gtest.h>

#include "learn_eval.hpp"

namespace le = situated::tools::learn_eval;

TEST(LearnEval, MseIsPerStepAndUnit) {
  EXPECT_DOUBLE_EQ(le::mse({{0.0, 0.0}, {1.0, 1.0}}, {{0.0, 1.0}, {1.0, 1.0}}), 0.25);
  EXPECT_DOUBLE_EQ(le::mse({}, {}), 0.0);
  EXPECT_THROW(le::mse({{0.0}}, {}), std::invalid_argument);
  EXPECT_THROW(le::mse({{0.0}}, {{0.0, 1.0}}), std::invalid_argument);
}

TEST(LearnEval, SituatesAfterTwoGoodPredictionsInARow) {
  const std::vector<le::Vec> errors{{}, {0.1, 0.1}, {0.3, 0.0}, {0.1, 0.14}, {0.0, 0.0}, {0.5, 0.5}};
  // observation 1 good, 2 bad, 3 and 4 good: situated at observation index 4, i.e. 5 steps
  EXPECT_EQ(le::steps_to_situate(errors, 0.15, 2), 5);
  EXPECT_EQ(le::steps_to_situate(errors, 0.15, 3), 0);
  EXPECT_EQ(le::steps_to_situate(errors, 0.35, 2), 3);
}

// A deterministic two-state world seen through one ambiguous input: A (0.1) -x-> ... The
// memoryless predictor averages over what followed the same input and decision.
TEST(LearnEval, MemorylessAveragesWhatFollowedTheSameKey) {
  // key = unit 0; unit 1 is continuous and ignored by the key
  const std::vector<le::Step> train{{{0.1, 0.2}, 0}, {{0.9, 0.3}, 1}, {{0.1, 0.4}, 0}, {{0.5, 0.5}, 1}, {{0.1, 0.6}, 1}};
  const le::Memoryless m(train, {0});
  // after (0.1, x=0): 0.9/0.3 and 0.5/0.5
  const le::Vec p = m.predict({0.1, 0.99}, 0);
  EXPECT_NEAR(p[0], 0.7, 1e-12);
  EXPECT_NEAR(p[1], 0.4, 1e-12);
  // an unseen key goes to the nearest key with that decision: 0.5 -> (0.5, x=1) -> 0.1/0.6
  const le::Vec q = m.predict({0.45, 0.0}, 1);
  EXPECT_NEAR(q[0], 0.1, 1e-12);
  EXPECT_NEAR(q[1], 0.6, 1e-12);
  // closed loop chains its own predictions
  const std::vector<le::Vec> look = m.lookahead({0.9, 0.0}, {1, 0});
  ASSERT_EQ(look.size(), 2u);
  EXPECT_NEAR(look[0][0], 0.1, 1e-12);
  EXPECT_NEAR(look[1][0], 0.7, 1e-12);
}

TEST(LearnEval, MeanAndMemorylessErrors) {
  const std::vector<le::Step> s{{{0.0, 1.0}, 0}, {{1.0, 0.0}, 1}};
  const le::Vec mean = le::mean_p(s);
  EXPECT_DOUBLE_EQ(mean[0], 0.5);
  EXPECT_DOUBLE_EQ(mean[1], 0.5);
  const le::Memoryless m(s, {0});
  const std::vector<le::Vec> e = le::memoryless_errors(m, s);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(e[0].empty());
  EXPECT_NEAR(e[1][0], 0.0, 1e-12);  // it has seen exactly this transition
  EXPECT_THROW(le::Memoryless(s, {5}), std::invalid_argument);
}
