// Synthetic range-profile data for the Kohonen map tests and the measurement tool.
#pragma once

#include "situated/core/random.hpp"

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace situated::som::test {

// A range profile (m) with one opening: base + height exp(-(i - centre)^2 / (2 width^2)).
inline Eigen::RowVectorXd peak_profile(int dim, double centre, double width = 1.5,
                                       double base = 0.5, double height = 3.0) {
  Eigen::RowVectorXd r(dim);
  for (int i = 0; i < dim; ++i) {
    const double x = (static_cast<double>(i) - centre) / width;
    r(i) = base + height * std::exp(-0.5 * x * x);
  }
  return r;
}

// n samples on a 1-D curve in dim-D space: the opening sweeping from beam 2 to beam dim - 3,
// in order along the curve (parameter s_i = i / (n - 1)).
inline Eigen::MatrixXd curve_samples(int n, int dim) {
  Eigen::MatrixXd s(n, dim);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n - 1);
    s.row(i) = peak_profile(dim, 2.0 + u * static_cast<double>(dim - 5));
  }
  return s;
}

// n samples uniform in the unit square, embedded in dim-D space along two random orthonormal
// directions (offset by a constant profile of 1 m).
inline Eigen::MatrixXd square_samples(int n, int dim, Rng& rng) {
  Eigen::VectorXd u(dim), w(dim);
  for (int i = 0; i < dim; ++i) {
    u(i) = rng.normal();
    w(i) = rng.normal();
  }
  // Gram-Schmidt: u / |u|, then w minus its projection on u, normalised.
  u.normalize();
  w -= w.dot(u) * u;
  w.normalize();
  Eigen::MatrixXd s(n, dim);
  for (int i = 0; i < n; ++i) {
    const double a = rng.uniform();
    const double b = rng.uniform();
    s.row(i) = (Eigen::VectorXd::Ones(dim) + a * u + b * w).transpose();
  }
  return s;
}

// k clusters of per noisy profiles each: cluster c has its opening at beam 2 + c * spacing and
// Gaussian noise of noise_m (m) on every beam. labels receives each row's cluster.
inline Eigen::MatrixXd cluster_samples(int k, int per, int dim, double spacing, double noise_m,
                                       Rng& rng, std::vector<int>& labels) {
  Eigen::MatrixXd s(k * per, dim);
  labels.assign(static_cast<std::size_t>(k * per), 0);
  for (int c = 0; c < k; ++c) {
    const Eigen::RowVectorXd proto = peak_profile(dim, 2.0 + spacing * c);
    for (int i = 0; i < per; ++i) {
      const int row = c * per + i;
      for (int d = 0; d < dim; ++d) s(row, d) = proto(d) + noise_m * rng.normal();
      labels[static_cast<std::size_t>(row)] = c;
    }
  }
  return s;
}

// A codebook-sized matrix of values uniform in the per-column range of the samples.
inline Eigen::MatrixXd random_weights(const Eigen::MatrixXd& samples, int nodes, Rng& rng) {
  const Eigen::RowVectorXd lo = samples.colwise().minCoeff();
  const Eigen::RowVectorXd hi = samples.colwise().maxCoeff();
  Eigen::MatrixXd w(nodes, samples.cols());
  for (int j = 0; j < nodes; ++j) {
    for (Eigen::Index d = 0; d < samples.cols(); ++d) w(j, d) = rng.uniform(lo(d), hi(d));
  }
  return w;
}

}  // namespace situated::som::test
