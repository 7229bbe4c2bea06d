#include "situated/som/lattice.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace situated::som {
namespace {

TEST(SomLattice, NodeCount) {
  EXPECT_EQ(node_count(LatticeShape{1, 6}), 6);
  EXPECT_EQ(node_count(LatticeShape{2, 6}), 36);
  EXPECT_EQ(node_count(LatticeShape{3, 6}), 216);
  EXPECT_EQ(node_count(lattice_shape_defaults()), 216);  // the paper's 3 x 6
}

TEST(SomLattice, IndexCoordinatesRoundTrip) {
  for (const LatticeShape shape : {LatticeShape{1, 2}, LatticeShape{1, 7}, LatticeShape{2, 3},
                                   LatticeShape{2, 6}, LatticeShape{3, 2}, LatticeShape{3, 6}}) {
    std::set<std::vector<int>> seen;
    for (int j = 0; j < node_count(shape); ++j) {
      const Eigen::VectorXi c = coordinates(shape, j);
      ASSERT_EQ(c.size(), shape.dims);
      EXPECT_GE(c.minCoeff(), 0);
      EXPECT_LT(c.maxCoeff(), shape.side);
      EXPECT_EQ(node_index(shape, c), j) << "dims " << shape.dims << " side " << shape.side;
      seen.insert(std::vector<int>(c.data(), c.data() + c.size()));
    }
    EXPECT_EQ(static_cast<int>(seen.size()), node_count(shape));  // a bijection
  }
}

TEST(SomLattice, AxisZeroVariesFastest) {
  const LatticeShape shape{3, 6};
  EXPECT_EQ(coordinates(shape, 1), Eigen::Vector3i(1, 0, 0));
  EXPECT_EQ(coordinates(shape, 6), Eigen::Vector3i(0, 1, 0));
  EXPECT_EQ(coordinates(shape, 36), Eigen::Vector3i(0, 0, 1));
  EXPECT_EQ(node_index(shape, Eigen::Vector3i(5, 4, 3)), 5 + 4 * 6 + 3 * 36);
  const Eigen::MatrixXd table = coordinate_table(shape);
  ASSERT_EQ(table.rows(), 216);
  ASSERT_EQ(table.cols(), 3);
  EXPECT_EQ(table.row(5 + 4 * 6 + 3 * 36), Eigen::RowVector3d(5, 4, 3));
}

TEST(SomLattice, DistancesAndAdjacency) {
  const LatticeShape shape{3, 6};
  const int a = node_index(shape, Eigen::Vector3i(2, 2, 2));
  const int along = node_index(shape, Eigen::Vector3i(3, 2, 2));
  const int diagonal = node_index(shape, Eigen::Vector3i(3, 3, 2));
  const int far = node_index(shape, Eigen::Vector3i(4, 2, 2));
  EXPECT_EQ(manhattan_distance(shape, a, along), 1);
  EXPECT_EQ(manhattan_distance(shape, a, diagonal), 2);
  EXPECT_EQ(chebyshev_distance(shape, a, diagonal), 1);
  EXPECT_EQ(chebyshev_distance(shape, a, far), 2);
  EXPECT_DOUBLE_EQ(squared_lattice_distance(shape, a, diagonal), 2.0);
  EXPECT_TRUE(adjacent(shape, a, along, Adjacency::kManhattan));
  EXPECT_FALSE(adjacent(shape, a, diagonal, Adjacency::kManhattan));
  EXPECT_TRUE(adjacent(shape, a, diagonal, Adjacency::kChebyshev));
  EXPECT_FALSE(adjacent(shape, a, far, Adjacency::kChebyshev));
  EXPECT_FALSE(adjacent(shape, a, a, Adjacency::kChebyshev));
  // Neighbour counts of an interior node: 2 l and 3^l - 1.
  int manhattan = 0;
  int chebyshev = 0;
  for (int j = 0; j < node_count(shape); ++j) {
    manhattan += adjacent(shape, a, j, Adjacency::kManhattan) ? 1 : 0;
    chebyshev += adjacent(shape, a, j, Adjacency::kChebyshev) ? 1 : 0;
  }
  EXPECT_EQ(manhattan, 6);
  EXPECT_EQ(chebyshev, 26);
}

}  // namespace
}  // namespace situated::som
