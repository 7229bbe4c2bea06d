#include "situated/som/codebook.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace situated::som {
namespace {

std::string str(Eigen::Index v) { return std::to_string(static_cast<long long>(v)); }

void check_vector(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() != codebook.dimension()) {
    throw std::invalid_argument("v: dimension " + str(v.size()) +
                                " does not match the codebook dimension " +
                                str(codebook.dimension()));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i))) {
      throw std::invalid_argument("v: NaN or infinite value at entry " + str(i));
    }
  }
}

// Best two units by squared Euclidean distance, ties to the lower index; no validation.
BestTwo best_two_unchecked(const Codebook& codebook,
                           const Eigen::Ref<const Eigen::RowVectorXd>& v) {
  // Squared Euclidean distance from v to every reference vector: |w_j - v|^2.
  const Eigen::VectorXd d2 = (codebook.weights.rowwise() - v).rowwise().squaredNorm();
  BestTwo b;
  double d_first = std::numeric_limits<double>::infinity();
  double d_second = std::numeric_limits<double>::infinity();
  b.first = -1;
  b.second = -1;
  for (Eigen::Index j = 0; j < d2.size(); ++j) {
    const double d = d2(j);
    if (d < d_first) {
      d_second = d_first;
      b.second = b.first;
      d_first = d;
      b.first = static_cast<int>(j);
    } else if (d < d_second) {
      d_second = d;
      b.second = static_cast<int>(j);
    }
  }
  b.first_distance = std::sqrt(d_first);
  b.second_distance = std::sqrt(d_second);
  return b;
}

}  // namespace

void validate(const Codebook& codebook) {
  validate(codebook.shape);
  const int n = node_count(codebook.shape);
  if (codebook.weights.rows() != n) {
    throw std::invalid_argument("Codebook.weights: " + str(codebook.weights.rows()) +
                                " rows, the lattice has " + std::to_string(n) + " nodes");
  }
  if (codebook.weights.cols() < 1) {
    throw std::invalid_argument("Codebook.weights: dimension must be >= 1 (got 0 columns)");
  }
  if (!codebook.weights.allFinite()) {
    throw std::invalid_argument("Codebook.weights: NaN or infinite value");
  }
}

void validate_samples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const char* what,
                      Eigen::Index dimension) {
  const std::string name(what);
  if (samples.rows() == 0) throw std::invalid_argument(name + ": empty sample set (0 rows)");
  if (samples.cols() == 0) {
    throw std::invalid_argument(name + ": sample dimension must be >= 1 (got 0 columns)");
  }
  if (dimension >= 0 && samples.cols() != dimension) {
    throw std::invalid_argument(name + ": sample dimension " + str(samples.cols()) +
                                " does not match the codebook dimension " + str(dimension));
  }
  for (Eigen::Index c = 0; c < samples.cols(); ++c) {
    for (Eigen::Index r = 0; r < samples.rows(); ++r) {
      if (!std::isfinite(samples(r, c))) {
        throw std::invalid_argument(name + ": NaN or infinite value at row " + str(r) +
                                    ", column " + str(c));
      }
    }
  }
}

int winner(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (codebook.metric == Metric::kEuclidean) return best_two(codebook, v).first;
  validate(codebook);
  check_vector(codebook, v);
  return nearest_row(codebook.weights, v.transpose(), codebook.metric);
}

int nearest_row(const Eigen::Ref<const Eigen::MatrixXd>& weights, const Eigen::Ref<const Eigen::RowVectorXd>& v,
                Metric metric) {
  // |w_j - v|^2 (Euclidean, squared) or sum_i |w_ji - v_i| (Manhattan) for every node j.
  const Eigen::VectorXd d = metric == Metric::kManhattan ? Eigen::VectorXd((weights.rowwise() - v).cwiseAbs().rowwise().sum())
                                                         : Eigen::VectorXd((weights.rowwise() - v).rowwise().squaredNorm());
  Eigen::Index best = 0;
  for (Eigen::Index j = 1; j < d.size(); ++j) {
    if (d(j) < d(best)) best = j;
  }
  return static_cast<int>(best);
}

BestTwo best_two(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v) {
  validate(codebook);
  check_vector(codebook, v);
  return best_two_unchecked(codebook, v.transpose());
}

double quantisation_error(const Codebook& codebook,
                          const Eigen::Ref<const Eigen::MatrixXd>& samples) {
  return quality(codebook, samples).quantisation_error;
}

double topographic_error(const Codebook& codebook,
                         const Eigen::Ref<const Eigen::MatrixXd>& samples, Adjacency adjacency) {
  return quality(codebook, samples, adjacency).topographic_error;
}

Quality quality(const Codebook& codebook, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                Adjacency adjacency) {
  validate(codebook);
  validate_samples(samples, "samples", codebook.dimension());
  // QE = mean_i |v_i - w_c(i)|; TE = mean_i [first and second BMU of v_i not adjacent].
  double distance_sum = 0.0;
  Eigen::Index errors = 0;
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    const BestTwo b = best_two_unchecked(codebook, samples.row(i));
    distance_sum += b.first_distance;
    if (!adjacent(codebook.shape, b.first, b.second, adjacency)) ++errors;
  }
  const double n = static_cast<double>(samples.rows());
  Quality q;
  q.quantisation_error = distance_sum / n;
  q.topographic_error = static_cast<double>(errors) / n;
  return q;
}

}  // namespace situated::som
