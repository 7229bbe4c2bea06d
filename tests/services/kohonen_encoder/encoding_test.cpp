#include "situated/kohonen_encoder/encoding.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "situated/som/lattice.hpp"

namespace ke = situated::kohonen_encoder;
namespace som = situated::som;

namespace {
// A 3 x 6 lattice whose node j has the constant profile j (so the winner of a constant profile
// v is node round(v)).
som::Codebook ramp() {
  som::Codebook cb;
  cb.shape.dims = 3;
  cb.shape.side = 6;
  const int n = som::node_count(cb.shape);
  cb.weights.resize(n, 24);
  for (int j = 0; j < n; ++j) cb.weights.row(j).setConstant(j);
  return cb;
}
}  // namespace

TEST(Encoding, PapersFiveUnits) {
  const som::Codebook cb = ramp();
  const ke::EncodingConfig cfg = ke::default_encoding_config();
  EXPECT_EQ(ke::sensory_units(cb, cfg), 5);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(24, 7.2);  // node 7
  const ke::Encoded e = ke::encode(cb, v, 2.5, false, cfg);
  EXPECT_EQ(e.winner, 7);
  ASSERT_EQ(e.p.size(), 5);
  const Eigen::VectorXd a = som::node_address(cb.shape, 7, cfg.address);
  EXPECT_TRUE(e.p.head(3).isApprox(a));
  EXPECT_NEAR(e.p[3], 0.1 + 0.8 * 0.5, 1e-12);  // 2.5 m of a 5 m scale
  EXPECT_DOUBLE_EQ(e.p[4], 0.1);                 // a branch
  for (int i = 0; i < 5; ++i) {
    EXPECT_GE(e.p[i], 0.1);
    EXPECT_LE(e.p[i], 0.9);
  }
}

TEST(Encoding, TerminalFlagAndLongDistancesSaturate) {
  const som::Codebook cb = ramp();
  ke::EncodingConfig cfg = ke::default_encoding_config();
  const ke::Encoded e = ke::encode(cb, Eigen::VectorXd::Zero(24), 12.0, true, cfg);
  EXPECT_DOUBLE_EQ(e.p[3], 0.9);
  EXPECT_DOUBLE_EQ(e.p[4], 0.9);
  cfg.terminal_flag = false;
  EXPECT_EQ(ke::encode(cb, Eigen::VectorXd::Zero(24), 1.0, true, cfg).p.size(), 4);
}

TEST(Encoding, BadInputIsNamed) {
  const som::Codebook cb = ramp();
  const ke::EncodingConfig cfg = ke::default_encoding_config();
  EXPECT_THROW(ke::encode(cb, Eigen::VectorXd::Zero(10), 1.0, false, cfg), std::invalid_argument);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(24);
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ke::encode(cb, nan, 1.0, false, cfg), std::invalid_argument);
  EXPECT_THROW(ke::encode(cb, Eigen::VectorXd::Zero(24), -1.0, false, cfg), std::invalid_argument);
  ke::EncodingConfig bad = cfg;
  bad.distance_scale = 0.0;
  try {
    ke::validate(bad);
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("distance_scale"), std::string::npos);
  }
}

TEST(Encoding, SoftAddressReplacesOnlyTheLatticeUnits) {
  const som::Codebook cb = ramp();
  ke::EncodingConfig cfg = ke::default_encoding_config();
  cfg.soft_address = 2.0;  // input units: the ramp's nodes are sqrt(24) apart per step
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(24, 7.5);  // halfway between nodes 7 and 8
  const ke::Encoded e = ke::encode(cb, v, 2.5, true, cfg);
  EXPECT_EQ(e.winner, 7);  // the winner is still reported (lower index on a tie)
  EXPECT_TRUE(e.p.head(3).isApprox(som::soft_address(cb, v, 2.0, cfg.address)));
  const Eigen::VectorXd a7 = som::node_address(cb.shape, 7, cfg.address), a8 = som::node_address(cb.shape, 8, cfg.address);
  EXPECT_NEAR(e.p[0], 0.5 * (a7[0] + a8[0]), 0.02);  // between the two winners' coordinates
  EXPECT_NEAR(e.p[3], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(e.p[4], 0.9);
  ke::EncodingConfig bad = cfg;
  bad.soft_address = -1.0;
  try {
    ke::validate(bad);
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("soft_address"), std::string::npos);
  }
}

TEST(Encoding, TheMetricDecidesTheWinner) {
  // Node 2 (profile 2) against node 3 (profile 3): a profile of 2 with one beam at 20 is nearer
  // to node 3 in the Euclidean distance (324 + 0 > 289 + 23), to node 2 in the Manhattan one.
  som::Codebook cb = ramp();
  Eigen::VectorXd v = Eigen::VectorXd::Constant(24, 2.0);
  v(0) = 20.0;
  const ke::EncodingConfig cfg;
  const int euclid = ke::encode(cb, v, 1.0, false, cfg).winner;
  cb.metric = som::Metric::kManhattan;  // the codebook's own metric decides
  const int manhattan = ke::encode(cb, v, 1.0, false, cfg).winner;
  EXPECT_EQ(manhattan, 2);
  EXPECT_GT(euclid, 2);
}
