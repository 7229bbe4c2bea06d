// Topology preservation: samples on a 1-D curve or a 2-D square in 24-D space.
#include "situated/som/som.hpp"

#include "som_test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace situated::som {
namespace {

constexpr int kDim = 24;

// Quantisation error of a codebook of values uniform in the data's bounding box.
double random_codebook_qe(const Eigen::MatrixXd& samples, const LatticeShape& shape) {
  Rng rng(99);
  Codebook cb;
  cb.shape = shape;
  cb.weights = test::random_weights(samples, node_count(shape), rng);
  return quantisation_error(cb, samples);
}

bool monotone(const std::vector<int>& w) {
  bool up = true;
  bool down = true;
  for (std::size_t i = 1; i < w.size(); ++i) {
    up = up && w[i] >= w[i - 1];
    down = down && w[i] <= w[i - 1];
  }
  return up || down;
}

class SomCurve : public ::testing::TestWithParam<std::pair<TrainRule, InitMethod>> {};

TEST_P(SomCurve, OneDimensionalLatticeOrdersTheCurve) {
  const LatticeShape shape{1, 10};
  const Eigen::MatrixXd samples = test::curve_samples(100, kDim);
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = GetParam().first;
  cfg.init = GetParam().second;
  cfg.epochs = 50;
  cfg.seed = 3;
  const Codebook cb = train(samples, shape, cfg);

  std::vector<int> winners;
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    winners.push_back(winner(cb, samples.row(i).transpose()));
  }
  EXPECT_TRUE(monotone(winners));
  EXPECT_EQ(std::set<int>(winners.begin(), winners.end()).size(), 10u);  // every node used
  const Quality q = quality(cb, samples);
  EXPECT_LT(q.topographic_error, 0.1);
  EXPECT_LT(q.quantisation_error, 0.25 * random_codebook_qe(samples, shape));
}

INSTANTIATE_TEST_SUITE_P(
    Rules, SomCurve,
    ::testing::Values(std::pair{TrainRule::kOnline, InitMethod::kLinearPca},
                      std::pair{TrainRule::kOnline, InitMethod::kRandomSamples},
                      std::pair{TrainRule::kBatch, InitMethod::kLinearPca},
                      std::pair{TrainRule::kBatch, InitMethod::kRandomSamples}));

class SomSquare : public ::testing::TestWithParam<std::pair<TrainRule, InitMethod>> {};

TEST_P(SomSquare, TwoDimensionalLatticeCoversTheSquare) {
  const LatticeShape shape{2, 6};
  Rng rng(11);
  const Eigen::MatrixXd samples = test::square_samples(200, kDim, rng);
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = GetParam().first;
  cfg.init = GetParam().second;
  cfg.epochs = 30;
  cfg.seed = 5;
  const Codebook cb = train(samples, shape, cfg);
  const Quality q = quality(cb, samples);
  EXPECT_LT(q.topographic_error, 0.1);
  EXPECT_LT(q.quantisation_error, 0.25 * random_codebook_qe(samples, shape));
  // Held-out samples from the same square fare as well.
  const Eigen::MatrixXd fresh = test::square_samples(200, kDim, rng);
  EXPECT_LT(topographic_error(cb, fresh), 0.1);
}

INSTANTIATE_TEST_SUITE_P(
    Rules, SomSquare,
    ::testing::Values(std::pair{TrainRule::kOnline, InitMethod::kLinearPca},
                      std::pair{TrainRule::kOnline, InitMethod::kRandomSamples},
                      std::pair{TrainRule::kBatch, InitMethod::kLinearPca},
                      std::pair{TrainRule::kBatch, InitMethod::kRandomSamples}));

TEST(SomTraining, ErrorsFallOverEpochs) {
  const LatticeShape shape{2, 6};
  Rng rng(4);
  const Eigen::MatrixXd samples = test::square_samples(100, kDim, rng);
  TrainConfig cfg = train_config_defaults(shape);
  cfg.epochs = 20;
  std::vector<EpochReport> reports;
  const Codebook cb = train(samples, shape, cfg, [&](const EpochReport& r) {
    reports.push_back(r);
  });
  ASSERT_EQ(reports.size(), 20u);
  EXPECT_EQ(reports.front().epoch, 0);
  EXPECT_EQ(reports.back().epoch, 19);
  EXPECT_EQ(reports.back().epochs, 20);
  EXPECT_NEAR(reports.back().alpha, cfg.alpha1, 1e-12);
  EXPECT_NEAR(reports.back().sigma, cfg.sigma1, 1e-12);
  EXPECT_LT(reports.back().quantisation_error, reports.front().quantisation_error);
  EXPECT_DOUBLE_EQ(reports.back().quantisation_error, quantisation_error(cb, samples));
  // Initialisation: the PCA grid already orders the square; random samples do not.
  const Codebook pca = initial_codebook(samples, shape, InitMethod::kLinearPca, 1);
  const Codebook rnd = initial_codebook(samples, shape, InitMethod::kRandomSamples, 1);
  EXPECT_LT(topographic_error(pca, samples), 0.1);
  EXPECT_GT(topographic_error(rnd, samples), 0.5);
}

TEST(SomTraining, DecaySchedule) {
  EXPECT_DOUBLE_EQ(decay(0.5, 0.01, 0, 100), 0.5);
  EXPECT_NEAR(decay(0.5, 0.01, 99, 100), 0.01, 1e-15);
  EXPECT_NEAR(decay(3.0, 0.5, 50, 101), std::sqrt(3.0 * 0.5), 1e-12);  // geometric midpoint
  EXPECT_DOUBLE_EQ(decay(3.0, 0.5, 0, 1), 3.0);
}

}  // namespace
}  // namespace situated::som
