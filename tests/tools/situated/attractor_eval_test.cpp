// The measurements of `situated experiment attractor`: set distances, scale, correlation
// dimension and clustering on sets whose answers are known.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <numbers>

#include "attractor_eval.hpp"
#include "situated/core/random.hpp"

namespace ae = situated::tools::attractor_eval;

namespace {

// n points evenly on the unit circle (2 x n), phase-shifted by `phase` of a step.
Eigen::MatrixXd circle(int n, double phase = 0.0) {
  Eigen::MatrixXd p(2, n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + phase) / n;
    p(0, i) = std::cos(a);
    p(1, i) = std::sin(a);
  }
  return p;
}

// n points at uniformly random angles on the unit circle (as an orbit samples a curve).
Eigen::MatrixXd random_circle(int n, uint64_t seed) {
  situated::Rng rng(seed);
  Eigen::MatrixXd p(2, n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * rng.uniform();
    p(0, i) = std::cos(a);
    p(1, i) = std::sin(a);
  }
  return p;
}

// n points uniform in the unit square (2 x n), or cube (3 x n).
Eigen::MatrixXd uniform(int dims, int n, uint64_t seed) {
  situated::Rng rng(seed);
  Eigen::MatrixXd p(dims, n);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dims; ++d) p(d, i) = rng.uniform();
  return p;
}

}  // namespace

TEST(AttractorEval, RmsRadiusOfACircleIsItsRadius) {
  const Eigen::MatrixXd c = 3.0 * circle(400);
  EXPECT_NEAR(ae::rms_radius(c), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(ae::rms_radius(Eigen::MatrixXd::Zero(2, 1)), 0.0);
}

TEST(AttractorEval, IdenticalSetsAreAtDistanceZeroAndAShiftedSetFarther) {
  const Eigen::MatrixXd a = uniform(2, 300, 1);
  const ae::SetDistance same = ae::set_distance(a, a);
  EXPECT_DOUBLE_EQ(same.mean_nn, 0.0);
  EXPECT_DOUBLE_EQ(same.hausdorff, 0.0);
  // Shifted by 0.5 along x: at least part of each set is far from the other.
  Eigen::MatrixXd b = a;
  b.row(0).array() += 0.5;
  const ae::SetDistance shifted = ae::set_distance(a, b);
  EXPECT_GT(shifted.mean_nn, 0.1);
  EXPECT_NEAR(shifted.hausdorff, 0.5, 0.05);
  // Shifted by 3 (beyond the set): every nearest neighbour is at least 2 away.
  b.row(0).array() += 2.5;
  const ae::SetDistance far = ae::set_distance(a, b);
  EXPECT_GT(far.mean_nn, 2.0);
  EXPECT_GT(far.mean_nn, shifted.mean_nn);
  // Two samples of one square are close compared with its scale (about 0.41).
  const ae::SetDistance resampled = ae::set_distance(a, uniform(2, 300, 2));
  EXPECT_LT(resampled.mean_nn, 0.05);
  EXPECT_GT(resampled.mean_nn, 0.0);
  // A subset: every point of it is in the set (one way 0), not the other way.
  const ae::SetDistance sub = ae::set_distance(a.leftCols(50), a);
  EXPECT_DOUBLE_EQ(sub.mean_nn_ab, 0.0);
  EXPECT_GT(sub.mean_nn_ba, 0.0);
  EXPECT_THROW(ae::set_distance(a, Eigen::MatrixXd(3, 4)), std::invalid_argument);
  EXPECT_THROW(ae::set_distance(a, Eigen::MatrixXd(2, 0)), std::invalid_argument);
}

TEST(AttractorEval, PointwiseDistanceComparesOrbitsStepByStep) {
  const Eigen::MatrixXd a = circle(100);
  EXPECT_DOUBLE_EQ(ae::pointwise_distance(a, a), 0.0);
  // The same circle half a turn on: each point is a diameter away, the sets coincide.
  Eigen::MatrixXd b(2, 100);
  b << a.rightCols(50), a.leftCols(50);
  EXPECT_NEAR(ae::pointwise_distance(a, b), 2.0, 1e-9);
  EXPECT_NEAR(ae::set_distance(a, b).mean_nn, 0.0, 1e-12);
  EXPECT_THROW(ae::pointwise_distance(a, a.leftCols(10)), std::invalid_argument);
}

TEST(AttractorEval, CorrelationDimensionOfACircleIsOneOfASquareTwoOfACubeThree) {
  const ae::CorrelationDimension line = ae::correlation_dimension(random_circle(1500, 6));
  EXPECT_NEAR(line.dimension, 1.0, 0.1);
  EXPECT_GT(line.fit_r2, 0.99);
  EXPECT_GT(line.r_hi, line.r_lo);
  EXPECT_EQ(line.r.size(), 12u);
  const ae::CorrelationDimension square = ae::correlation_dimension(uniform(2, 1500, 3));
  EXPECT_NEAR(square.dimension, 2.0, 0.25);
  const ae::CorrelationDimension cube = ae::correlation_dimension(uniform(3, 1500, 4));
  EXPECT_NEAR(cube.dimension, 3.0, 0.4);
  EXPECT_GT(cube.dimension, square.dimension + 0.5);
  EXPECT_GT(square.dimension, line.dimension + 0.5);
  // The circle embedded in 4 dimensions is still one-dimensional.
  Eigen::MatrixXd c4 = Eigen::MatrixXd::Zero(4, 1500);
  c4.topRows(2) = random_circle(1500, 7);
  EXPECT_NEAR(ae::correlation_dimension(c4).dimension, 1.0, 0.1);
}

TEST(AttractorEval, AFiniteSetHasDimensionZero) {
  // A period-3 orbit: 3 points repeated (a third of the pairs coincide, more than q_hi).
  Eigen::MatrixXd p(2, 300);
  for (int i = 0; i < 300; ++i) p.col(i) = circle(3).col(i % 3);
  const ae::CorrelationDimension d = ae::correlation_dimension(p);
  EXPECT_DOUBLE_EQ(d.dimension, 0.0);
  EXPECT_GT(d.coincident_pairs, 0.3);
  // A fixed point.
  EXPECT_DOUBLE_EQ(ae::correlation_dimension(Eigen::MatrixXd::Ones(4, 50)).dimension, 0.0);
  EXPECT_THROW(ae::correlation_dimension(Eigen::MatrixXd::Ones(2, 2)), std::invalid_argument);
  ae::CorrelationConfig bad = ae::correlation_config_defaults();
  bad.q_lo = 0.5;
  EXPECT_THROW(ae::correlation_dimension(p, bad), std::invalid_argument);
}

TEST(AttractorEval, LargeSetsAreThinned) {
  ae::CorrelationConfig cfg = ae::correlation_config_defaults();
  cfg.max_points = 500;
  const ae::CorrelationDimension d = ae::correlation_dimension(random_circle(5000, 8), cfg);
  EXPECT_EQ(d.points, 500);
  EXPECT_NEAR(d.dimension, 1.0, 0.1);
}

TEST(AttractorEval, LeaderClustersFindSeparatedBlobs) {
  // Three blobs of 0.02 spread around (0,0), (1,0) and (0,1), of 50, 30 and 20 points.
  situated::Rng rng(5);
  const double centres[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  const int sizes[3] = {50, 30, 20};
  Eigen::MatrixXd p(2, 100);
  int k = 0;
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < sizes[b]; ++i, ++k) {
      p(0, k) = centres[b][0] + 0.02 * rng.normal();
      p(1, k) = centres[b][1] + 0.02 * rng.normal();
    }
  const ae::Clusters c = ae::leader_clusters(p, 0.2);
  ASSERT_EQ(c.centres.cols(), 3);
  EXPECT_EQ(c.counts, (std::vector<int>{50, 30, 20}));
  EXPECT_NEAR(c.centres(0, 1), 1.0, 0.02);  // the second largest is the blob at (1, 0)
  EXPECT_EQ(c.assignment.front(), 0);
  EXPECT_EQ(c.assignment.back(), 2);
  // A radius larger than the blobs' separation merges them all.
  EXPECT_EQ(ae::leader_clusters(p, 5.0).centres.cols(), 1);
  EXPECT_THROW(ae::leader_clusters(p, 0.0), std::invalid_argument);
  // share_near: every point is near its own blob's centre, none near a far reference.
  EXPECT_DOUBLE_EQ(ae::share_near(p, c.centres, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(ae::share_near(p, c.centres.col(0), 0.2), 0.5);
  EXPECT_DOUBLE_EQ(ae::share_near(p, Eigen::MatrixXd::Constant(2, 1, 10.0), 0.2), 0.0);
}
