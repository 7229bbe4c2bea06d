// Bad inputs give std::invalid_argument naming the field.
#include "situated/som/som.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace situated::som {
namespace {

void expect_invalid(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

Eigen::MatrixXd samples(int n = 10, int dim = 24) {
  Eigen::MatrixXd s(n, dim);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) s(i, d) = std::sin(0.3 * i + 0.1 * d);
  }
  return s;
}

TEST(SomValidation, LatticeShape) {
  expect_invalid([] { node_count(LatticeShape{0, 6}); }, "LatticeShape.dims");
  expect_invalid([] { node_count(LatticeShape{-1, 6}); }, "LatticeShape.dims");
  expect_invalid([] { node_count(LatticeShape{3, 1}); }, "LatticeShape.side");
  expect_invalid([] { node_count(LatticeShape{8, 10}); }, "LatticeShape");
  expect_invalid([] { train(samples(), LatticeShape{0, 6}, train_config_defaults()); },
                 "LatticeShape.dims");
  expect_invalid([] { train(samples(), LatticeShape{3, 1}, train_config_defaults()); },
                 "LatticeShape.side");
  expect_invalid([] { coordinates(LatticeShape{2, 3}, 9); }, "node 9");
  expect_invalid([] { coordinates(LatticeShape{2, 3}, -1); }, "node -1");
  expect_invalid([] { node_index(LatticeShape{2, 3}, Eigen::Vector2i(1, 3)); }, "coords(1)");
  expect_invalid([] { node_index(LatticeShape{2, 3}, Eigen::Vector3i(1, 1, 1)); },
                 "LatticeShape.dims");
}

TEST(SomValidation, Samples) {
  const LatticeShape shape{2, 3};
  const TrainConfig cfg = train_config_defaults(shape);
  expect_invalid([&] { train(Eigen::MatrixXd(0, 24), shape, cfg); }, "empty sample set");
  expect_invalid([&] { train(Eigen::MatrixXd(5, 0), shape, cfg); }, "sample dimension");
  Eigen::MatrixXd nan = samples();
  nan(3, 7) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { train(nan, shape, cfg); }, "row 3, column 7");
  Eigen::MatrixXd inf = samples();
  inf(0, 0) = std::numeric_limits<double>::infinity();
  expect_invalid([&] { train(inf, shape, cfg); }, "NaN or infinite");
  expect_invalid([&] { initial_codebook(nan, shape, InitMethod::kLinearPca, 1); }, "row 3");

  TrainConfig quick = cfg;
  quick.epochs = 2;
  const Codebook cb = train(samples(), shape, quick);
  expect_invalid([&] { quality(cb, samples(10, 23)); }, "sample dimension 23");
  expect_invalid([&] { quantisation_error(cb, nan); }, "NaN");
  expect_invalid([&] { topographic_error(cb, Eigen::MatrixXd(0, 24)); }, "empty sample set");
  expect_invalid([&] { winner(cb, Eigen::VectorXd::Zero(23)); }, "v: dimension 23");
  Eigen::VectorXd v = Eigen::VectorXd::Zero(24);
  v(5) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { winner(cb, v); }, "entry 5");
  expect_invalid([&] { address(cb, v); }, "entry 5");
}

TEST(SomValidation, Codebook) {
  Codebook cb;
  cb.shape = LatticeShape{2, 3};
  cb.weights = Eigen::MatrixXd::Zero(8, 4);
  expect_invalid([&] { winner(cb, Eigen::VectorXd::Zero(4)); }, "Codebook.weights");
  cb.weights = Eigen::MatrixXd::Zero(9, 0);
  expect_invalid([&] { validate(cb); }, "Codebook.weights");
  cb.weights = Eigen::MatrixXd::Zero(9, 4);
  cb.weights(2, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { validate(cb); }, "Codebook.weights");
}

TEST(SomValidation, TrainConfig) {
  const LatticeShape shape{2, 3};
  const auto with = [&](const std::function<void(TrainConfig&)>& change) {
    TrainConfig c = train_config_defaults(shape);
    change(c);
    return [c, shape] { train(samples(), shape, c); };
  };
  expect_invalid(with([](TrainConfig& c) { c.epochs = 0; }), "TrainConfig.epochs");
  expect_invalid(with([](TrainConfig& c) { c.alpha0 = 0.0; }), "TrainConfig.alpha0");
  expect_invalid(with([](TrainConfig& c) { c.alpha1 = -0.1; }), "TrainConfig.alpha1");
  expect_invalid(with([](TrainConfig& c) { c.sigma0 = std::nan(""); }), "TrainConfig.sigma0");
  expect_invalid(with([](TrainConfig& c) { c.sigma1 = 0.0; }), "TrainConfig.sigma1");
  expect_invalid(with([](TrainConfig& c) { c.sigma1 = std::numeric_limits<double>::infinity(); }),
                 "TrainConfig.sigma1");
}

TEST(SomValidation, Address) {
  const LatticeShape shape{3, 6};
  expect_invalid([&] { node_address(shape, 0, AddressConfig{0.9, 0.1}); }, "AddressConfig.hi");
  expect_invalid([&] { node_address(shape, 0, AddressConfig{0.5, 0.5}); }, "AddressConfig.hi");
  expect_invalid([&] { node_address(shape, 0, AddressConfig{std::nan(""), 0.9}); },
                 "AddressConfig.lo");
  expect_invalid([&] { node_address(shape, 216); }, "node 216");
  expect_invalid([&] { nearest_node(shape, Eigen::Vector2d(0.5, 0.5)); }, "LatticeShape.dims");
  expect_invalid([&] { nearest_node(shape, Eigen::Vector3d(0.5, std::nan(""), 0.5)); },
                 "entry 1");
  expect_invalid([&] { nearest_node(LatticeShape{3, 1}, Eigen::Vector3d(0.5, 0.5, 0.5)); },
                 "LatticeShape.side");
}

TEST(SomValidation, SmallButValidInputsWork) {
  // One sample, the smallest lattice: training and encoding still work.
  const LatticeShape shape{1, 2};
  TrainConfig cfg = train_config_defaults(shape);
  cfg.epochs = 1;
  for (const InitMethod init : {InitMethod::kLinearPca, InitMethod::kRandomSamples}) {
    for (const TrainRule rule : {TrainRule::kOnline, TrainRule::kBatch}) {
      cfg.init = init;
      cfg.rule = rule;
      const Codebook cb = train(samples(1, 3), shape, cfg);
      EXPECT_TRUE(cb.weights.allFinite());
      EXPECT_EQ(cb.nodes(), 2);
      EXPECT_EQ(cb.dimension(), 3);
    }
  }
  // Input dimension below the lattice dimension: PCA init fills the spare axes with zeros.
  const Codebook cb = train(samples(20, 2), LatticeShape{3, 3}, train_config_defaults());
  EXPECT_TRUE(cb.weights.allFinite());
}

}  // namespace
}  // namespace situated::som
