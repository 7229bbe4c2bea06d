#include "situated/som/address.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace situated::som {

AddressConfig address_config_defaults() { return AddressConfig{0.1, 0.9}; }

void validate(const AddressConfig& config) {
  if (!std::isfinite(config.lo)) {
    throw std::invalid_argument("AddressConfig.lo must be finite");
  }
  if (!std::isfinite(config.hi) || !(config.hi > config.lo)) {
    throw std::invalid_argument("AddressConfig.hi must be finite and > AddressConfig.lo (got lo " +
                                std::to_string(config.lo) + ", hi " +
                                std::to_string(config.hi) + ")");
  }
}

Eigen::VectorXd node_address(const LatticeShape& shape, int node, const AddressConfig& config) {
  validate(config);
  const Eigen::VectorXi c = coordinates(shape, node);
  // Address scaling: a_k = lo + (hi - lo) c_k / (m - 1).
  const double step = (config.hi - config.lo) / static_cast<double>(shape.side - 1);
  const Eigen::VectorXd a = (config.lo + step * c.cast<double>().array()).matrix();
  return a;
}

Eigen::VectorXd address(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v,
                        const AddressConfig& config) {
  return node_address(codebook.shape, winner(codebook, v), config);
}

Eigen::VectorXd soft_address(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v, double width,
                             const AddressConfig& config) {
  if (!(width > 0.0) || !std::isfinite(width)) throw std::invalid_argument("soft address width must be finite and > 0");
  if (v.size() != codebook.dimension())
    throw std::invalid_argument("soft address: input of " + std::to_string(v.size()) + " values, the codebook has " +
                                std::to_string(codebook.dimension()));
  const Eigen::VectorXd d2 = (codebook.weights.rowwise() - v.transpose()).rowwise().squaredNorm();
  const double nearest = d2.minCoeff();
  // Gaussian weights relative to the winner's distance (the winner has weight 1).
  const Eigen::ArrayXd w = (-(d2.array() - nearest) / (2.0 * width * width)).exp();
  Eigen::VectorXd a = Eigen::VectorXd::Zero(codebook.shape.dims);
  for (int j = 0; j < codebook.nodes(); ++j) a += w[j] * node_address(codebook.shape, j, config);
  return a / w.sum();
}

int nearest_node(const LatticeShape& shape, const Eigen::Ref<const Eigen::VectorXd>& a,
                 const AddressConfig& config) {
  validate(shape);
  validate(config);
  if (a.size() != shape.dims) {
    throw std::invalid_argument("address: " + std::to_string(a.size()) +
                                " entries, LatticeShape.dims is " + std::to_string(shape.dims));
  }
  // Inverse scaling per axis: c_k = clamp(round((a_k - lo) (m - 1) / (hi - lo)), 0, m - 1).
  const double m1 = static_cast<double>(shape.side - 1);
  Eigen::VectorXi c(shape.dims);
  for (int k = 0; k < shape.dims; ++k) {
    if (!std::isfinite(a(k))) {
      throw std::invalid_argument("address: NaN or infinite value at entry " + std::to_string(k));
    }
    const double x = std::round((a(k) - config.lo) * m1 / (config.hi - config.lo));
    c(k) = static_cast<int>(std::clamp(x, 0.0, m1));
  }
  return node_index(shape, c);
}

Eigen::VectorXd decode(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& a,
                       const AddressConfig& config) {
  validate(codebook);
  const int node = nearest_node(codebook.shape, a, config);
  return codebook.weights.row(node).transpose();
}

}  // namespace situated::som
