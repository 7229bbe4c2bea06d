// Clustered data: noisy range profiles around k well-separated prototypes.
#include "situated/som/som.hpp"

#include "som_test_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace situated::som {
namespace {

constexpr int kDim = 24;

struct ClusterResult {
  std::vector<std::set<int>> nodes;  // winners of each cluster's samples
};

ClusterResult map_clusters(const Codebook& cb, const Eigen::MatrixXd& samples,
                           const std::vector<int>& labels, int k) {
  ClusterResult r;
  r.nodes.resize(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    r.nodes[static_cast<std::size_t>(labels[static_cast<std::size_t>(i)])].insert(
        winner(cb, samples.row(i).transpose()));
  }
  return r;
}

void expect_separated(const Codebook& cb, const ClusterResult& r, int max_chebyshev) {
  for (std::size_t c = 0; c < r.nodes.size(); ++c) {
    // One node, or nodes close together on the lattice.
    for (const int a : r.nodes[c]) {
      for (const int b : r.nodes[c]) {
        EXPECT_LE(chebyshev_distance(cb.shape, a, b), max_chebyshev) << "cluster " << c;
      }
    }
    // No node shared with another cluster.
    for (std::size_t d = c + 1; d < r.nodes.size(); ++d) {
      for (const int a : r.nodes[c]) EXPECT_EQ(r.nodes[d].count(a), 0u) << c << " vs " << d;
    }
  }
}

class SomClusters : public ::testing::TestWithParam<TrainRule> {};

// Fewer nodes than clusters would need to spread: 8 clusters on a 4 x 4 lattice. Every cluster
// lands on exactly one node, and distinct clusters on distinct nodes.
TEST_P(SomClusters, OneNodePerCluster) {
  Rng rng(21);
  std::vector<int> labels;
  const Eigen::MatrixXd samples = test::cluster_samples(8, 15, kDim, 2.5, 0.05, rng, labels);
  const LatticeShape shape{2, 4};
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = GetParam();
  cfg.epochs = 30;
  const Codebook cb = train(samples, shape, cfg);
  const ClusterResult r = map_clusters(cb, samples, labels, 8);
  for (const std::set<int>& n : r.nodes) EXPECT_EQ(n.size(), 1u);
  expect_separated(cb, r, 0);
  // Fresh samples of each cluster go to that cluster's node.
  std::vector<int> fresh_labels;
  const Eigen::MatrixXd fresh = test::cluster_samples(8, 5, kDim, 2.5, 0.05, rng, fresh_labels);
  const ClusterResult f = map_clusters(cb, fresh, fresh_labels, 8);
  for (std::size_t c = 0; c < f.nodes.size(); ++c) EXPECT_EQ(f.nodes[c], r.nodes[c]) << c;
}

// The paper's lattice (216 nodes) with 6 clusters: far more nodes than clusters, so the map
// resolves the noise inside a cluster and each cluster covers a patch of nodes (measured: 7-16
// nodes, lattice diameter 2-5, Chebyshev). No node serves two clusters, and fresh samples of a
// cluster land on its patch or next to it, never on another cluster's node.
TEST_P(SomClusters, PaperLatticeKeepsClustersApart) {
  Rng rng(21);
  std::vector<int> labels;
  const Eigen::MatrixXd samples = test::cluster_samples(6, 12, kDim, 3.5, 0.05, rng, labels);
  const LatticeShape shape = lattice_shape_defaults();
  TrainConfig cfg = train_config_defaults(shape);
  cfg.rule = GetParam();
  cfg.epochs = 20;
  const Codebook cb = train(samples, shape, cfg);
  const ClusterResult r = map_clusters(cb, samples, labels, 6);
  expect_separated(cb, r, shape.side);  // no shared nodes; any spread within the lattice
  std::vector<int> fresh_labels;
  const Eigen::MatrixXd fresh = test::cluster_samples(6, 5, kDim, 3.5, 0.05, rng, fresh_labels);
  const ClusterResult f = map_clusters(cb, fresh, fresh_labels, 6);
  for (std::size_t c = 0; c < f.nodes.size(); ++c) {
    for (const int a : f.nodes[c]) {
      int nearest = shape.side;
      for (const int b : r.nodes[c]) nearest = std::min(nearest, chebyshev_distance(shape, a, b));
      EXPECT_LE(nearest, 1) << "cluster " << c;
      for (std::size_t d = 0; d < r.nodes.size(); ++d) {
        if (d != c) {
          EXPECT_EQ(r.nodes[d].count(a), 0u) << "cluster " << c << " on " << d;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, SomClusters,
                         ::testing::Values(TrainRule::kOnline, TrainRule::kBatch));

}  // namespace
}  // namespace situated::som
