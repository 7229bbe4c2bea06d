// The map's output: the winner's lattice address scaled into the sigmoid range, and back.
#include "situated/som/som.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace situated::som {
namespace {

// A 3 x 6 codebook in 3-D input space whose node j sits at its own lattice coordinates, so the
// winner of a point is the lattice point nearest to it.
Codebook identity_codebook() {
  Codebook cb;
  cb.shape = LatticeShape{3, 6};
  cb.weights = coordinate_table(cb.shape);
  return cb;
}

TEST(SomAddress, Scaling) {
  const LatticeShape shape{3, 6};
  const Eigen::VectorXd a = node_address(shape, node_index(shape, Eigen::Vector3i(0, 5, 2)));
  ASSERT_EQ(a.size(), 3);
  EXPECT_DOUBLE_EQ(a(0), 0.1);
  EXPECT_DOUBLE_EQ(a(1), 0.9);
  EXPECT_NEAR(a(2), 0.1 + 0.8 * 2.0 / 5.0, 1e-15);
  const AddressConfig unit{0.0, 1.0};
  const Eigen::VectorXd b = node_address(shape, node_index(shape, Eigen::Vector3i(1, 4, 3)), unit);
  EXPECT_NEAR(b(0), 0.2, 1e-15);
  EXPECT_NEAR(b(1), 0.8, 1e-15);
  EXPECT_NEAR(b(2), 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(address_config_defaults().lo, 0.1);
  EXPECT_DOUBLE_EQ(address_config_defaults().hi, 0.9);
}

TEST(SomAddress, AddressOfTheWinner) {
  const Codebook cb = identity_codebook();
  const Eigen::VectorXd a = address(cb, Eigen::Vector3d(4.2, 0.1, 2.8));
  EXPECT_NEAR(a(0), 0.1 + 0.8 * 4.0 / 5.0, 1e-15);
  EXPECT_NEAR(a(1), 0.1, 1e-15);
  EXPECT_NEAR(a(2), 0.1 + 0.8 * 3.0 / 5.0, 1e-15);
  EXPECT_EQ(winner(cb, Eigen::Vector3d(4.2, 0.1, 2.8)),
            node_index(cb.shape, Eigen::Vector3i(4, 0, 3)));
}

TEST(SomAddress, ManhattanWinnerDiscountsOneJumpingBeam) {
  // Two reference profiles of 24 beams: A (1 m) and B = A + 0.3 m on every beam. A visit of
  // A's place whose first beam returns the room behind a door frame (+4 m) is nearer to B in the
  // Euclidean distance and to A in the Manhattan one; with a smaller jump (+3 m) both say A.
  Codebook cb;
  cb.shape = LatticeShape{1, 2};
  cb.weights.resize(2, 24);
  cb.weights.row(0).setConstant(1.0);
  cb.weights.row(1).setConstant(1.3);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(24, 1.0);
  v(0) = 4.0;  // |v - A|^2 = 9, |v - B|^2 = 23 * 0.09 + 2.7^2 = 9.36; |v - A|_1 = 3, |v - B|_1 = 23 * 0.3 + 2.7 = 9.6
  EXPECT_EQ(winner(cb, v), 0);
  v(0) = 5.0;  // |v - A|^2 = 16 > |v - B|^2 = 2.07 + 13.69 = 15.76; |v - A|_1 = 4 < 6.9 + 3.7 = 10.6
  EXPECT_EQ(winner(cb, v), 1);  // the Euclidean winner (the default metric)
  Codebook l1 = cb;
  l1.metric = Metric::kManhattan;
  EXPECT_EQ(winner(l1, v), 0);
  EXPECT_EQ(nearest_row(cb.weights, v.transpose(), Metric::kManhattan), 0);
  // A tie goes to the lower index under both metrics.
  const Eigen::VectorXd mid = Eigen::VectorXd::Constant(24, 1.15);
  EXPECT_EQ(winner(l1, mid), 0);
  // The checks are the same as the Euclidean winner's.
  EXPECT_THROW(winner(l1, Eigen::VectorXd::Constant(23, 1.0)), std::invalid_argument);
  Eigen::VectorXd nan = v;
  nan(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(winner(l1, nan), std::invalid_argument);
}

TEST(SomAddress, InverseRoundTripAndNearest) {
  const LatticeShape shape{3, 6};
  const double half_step = 0.5 * 0.8 / 5.0;
  for (int j = 0; j < node_count(shape); ++j) {
    const Eigen::VectorXd a = node_address(shape, j);
    EXPECT_EQ(nearest_node(shape, a), j);
    // Anything within less than half a step on every axis comes back to the same node.
    const Eigen::Vector3d nudge(0.9 * half_step, -0.9 * half_step, 0.5 * half_step);
    EXPECT_EQ(nearest_node(shape, a + nudge), j);  // beyond the edges too (clamped)
  }
  // Beyond the grid: clamped to the boundary nodes.
  EXPECT_EQ(nearest_node(shape, Eigen::Vector3d(-3.0, 0.45, 7.0)),
            node_index(shape, Eigen::Vector3i(0, 2, 5)));  // 0.45 -> coordinate 2.19 -> 2
}

TEST(SomAddress, DecodeGivesThePrototype) {
  const Codebook cb = identity_codebook();
  const int node = node_index(cb.shape, Eigen::Vector3i(2, 3, 1));
  const Eigen::VectorXd proto = decode(cb, node_address(cb.shape, node));
  EXPECT_EQ(proto, cb.weights.row(node).transpose());
}

TEST(SomAddress, SoftAddressIsTheWinnersWhenNarrowAndMovesSmoothlyBetweenNodes) {
  const Codebook cb = identity_codebook();  // nodes 1 input unit apart
  const Eigen::Vector3d on_node(2.0, 3.0, 1.0);
  // Narrow: the winner's address.
  EXPECT_TRUE(soft_address(cb, on_node, 0.05).isApprox(address(cb, on_node), 1e-9));
  // Halfway between two nodes along axis 0: the mean of their addresses, where the winner jumps.
  const Eigen::Vector3d halfway(2.5, 3.0, 1.0);
  const Eigen::VectorXd a = soft_address(cb, halfway, 0.3);
  const Eigen::VectorXd lo = node_address(cb.shape, node_index(cb.shape, Eigen::Vector3i(2, 3, 1)));
  const Eigen::VectorXd hi = node_address(cb.shape, node_index(cb.shape, Eigen::Vector3i(3, 3, 1)));
  EXPECT_NEAR(a(0), 0.5 * (lo(0) + hi(0)), 1e-9);
  EXPECT_NEAR(a(1), lo(1), 1e-9);
  EXPECT_NEAR(a(2), lo(2), 1e-9);
  // Moving the input a little moves the soft address a little (no jump across the boundary).
  const Eigen::VectorXd left = soft_address(cb, Eigen::Vector3d(2.49, 3.0, 1.0), 0.3);
  const Eigen::VectorXd right = soft_address(cb, Eigen::Vector3d(2.51, 3.0, 1.0), 0.3);
  EXPECT_LT((right - left).norm(), 0.01);
  EXPECT_GT((address(cb, Eigen::Vector3d(2.51, 3.0, 1.0)) - address(cb, Eigen::Vector3d(2.49, 3.0, 1.0))).norm(), 0.1);
  // Stays inside the address range.
  EXPECT_GE(a.minCoeff(), address_config_defaults().lo);
  EXPECT_LE(a.maxCoeff(), address_config_defaults().hi);
  EXPECT_THROW(soft_address(cb, halfway, 0.0), std::invalid_argument);
  EXPECT_THROW(soft_address(cb, Eigen::Vector2d(1.0, 1.0), 0.3), std::invalid_argument);
}

TEST(SomAddress, OneDimensionalLattice) {
  const LatticeShape shape{1, 5};
  for (int j = 0; j < 5; ++j) {
    const Eigen::VectorXd a = node_address(shape, j);
    ASSERT_EQ(a.size(), 1);
    EXPECT_NEAR(a(0), 0.1 + 0.2 * j, 1e-15);
    EXPECT_EQ(nearest_node(shape, a), j);
  }
}

}  // namespace
}  // namespace situated::som
