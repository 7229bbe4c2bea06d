// Seeded determinism: the same seed gives the same codebook bit for bit.
#include "situated/som/som.hpp"

#include "som_test_data.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace situated::som {
namespace {

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

Eigen::MatrixXd data() {
  Rng rng(31);
  return test::square_samples(60, 24, rng);
}

Codebook run(TrainRule rule, InitMethod init, std::uint64_t seed) {
  const LatticeShape shape{2, 5};
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = rule;
  cfg.init = init;
  cfg.epochs = 10;
  cfg.seed = seed;
  return train(data(), shape, cfg);
}

class SomDeterminism : public ::testing::TestWithParam<TrainRule> {};

TEST_P(SomDeterminism, SameSeedSameCodebook) {
  for (const InitMethod init : {InitMethod::kLinearPca, InitMethod::kRandomSamples}) {
    const Codebook a = run(GetParam(), init, 42);
    const Codebook b = run(GetParam(), init, 42);
    EXPECT_TRUE(bitwise_equal(a.weights, b.weights));
  }
}

TEST_P(SomDeterminism, DifferentSeedDiffersWithRandomInit) {
  const Codebook a = run(GetParam(), InitMethod::kRandomSamples, 42);
  const Codebook b = run(GetParam(), InitMethod::kRandomSamples, 43);
  EXPECT_FALSE(bitwise_equal(a.weights, b.weights));
}

INSTANTIATE_TEST_SUITE_P(Rules, SomDeterminism,
                         ::testing::Values(TrainRule::kOnline, TrainRule::kBatch));

// The Manhattan winner search trains a map of its own, the same one every time (both rules).
TEST_P(SomDeterminism, ManhattanMetricIsDeterministicAndDiffers) {
  const LatticeShape shape{3, 6};
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = GetParam();
  cfg.epochs = 10;
  cfg.metric = Metric::kManhattan;
  const Codebook a = train(data(), shape, cfg);
  const Codebook b = train(data(), shape, cfg);
  EXPECT_TRUE(bitwise_equal(a.weights, b.weights));
  EXPECT_EQ(a.metric, Metric::kManhattan);  // the map keeps the metric it was trained with
  cfg.metric = Metric::kEuclidean;
  EXPECT_FALSE(bitwise_equal(a.weights, train(data(), shape, cfg).weights));
}

// The seed also drives the online rule's per-epoch shuffle; the batch rule from the PCA grid
// uses no random numbers at all.
TEST(SomDeterminism, SeedRoleWithPcaInit) {
  EXPECT_FALSE(bitwise_equal(run(TrainRule::kOnline, InitMethod::kLinearPca, 1).weights,
                             run(TrainRule::kOnline, InitMethod::kLinearPca, 2).weights));
  EXPECT_TRUE(bitwise_equal(run(TrainRule::kBatch, InitMethod::kLinearPca, 1).weights,
                            run(TrainRule::kBatch, InitMethod::kLinearPca, 2).weights));
}

TEST(SomDeterminism, InitialCodebookIsWhereTrainingStarts) {
  const Eigen::MatrixXd samples = data();
  const LatticeShape shape{2, 5};
  const Codebook a = initial_codebook(samples, shape, InitMethod::kRandomSamples, 7);
  const Codebook b = initial_codebook(samples, shape, InitMethod::kRandomSamples, 7);
  EXPECT_TRUE(bitwise_equal(a.weights, b.weights));
  // Random-sample init: every node is one of the samples, all distinct when N >= nodes.
  for (int j = 0; j < a.nodes(); ++j) {
    bool found = false;
    for (Eigen::Index i = 0; i < samples.rows() && !found; ++i) {
      found = a.weights.row(j) == samples.row(i);
    }
    EXPECT_TRUE(found) << "node " << j;
    for (int k = 0; k < j; ++k) EXPECT_NE(a.weights.row(j), a.weights.row(k));
  }
}

}  // namespace
}  // namespace situated::som
