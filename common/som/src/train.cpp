#include "situated/som/train.hpp"

#include "situated/core/random.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace situated::som {
namespace {

void check_positive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("TrainConfig.") + field +
                                " must be positive and finite (got " + std::to_string(v) + ")");
  }
}

// Fisher-Yates shuffle of order with the project's generator.
void shuffle(std::vector<Eigen::Index>& order, Rng& rng) {
  for (std::size_t i = order.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.below(i));
    std::swap(order[i - 1], order[j]);
  }
}

std::vector<Eigen::Index> identity_order(Eigen::Index n) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  return order;
}

Codebook linear_pca_init(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         const LatticeShape& shape) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index dim = samples.cols();
  // Sample mean and covariance: mu = mean_i v_i, C = sum_i (v_i - mu)(v_i - mu)^T / (N - 1).
  const Eigen::RowVectorXd mean = samples.colwise().mean();
  const Eigen::MatrixXd centred = samples.rowwise() - mean;
  const double denom = static_cast<double>(n > 1 ? n - 1 : 1);
  const Eigen::MatrixXd cov = (centred.transpose() * centred) / denom;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  if (eig.info() != Eigen::Success) {
    throw std::runtime_error("initial_codebook: eigen-decomposition of the covariance failed");
  }

  // Principal axes scaled to one standard deviation: a_k = sqrt(lambda_k) e_k, lambda descending,
  // each e_k signed so that its largest-magnitude entry is positive (a reproducible orientation).
  Eigen::MatrixXd axes = Eigen::MatrixXd::Zero(dim, shape.dims);
  for (int k = 0; k < shape.dims && k < dim; ++k) {
    const Eigen::Index col = dim - 1 - k;  // eigenvalues come in ascending order
    Eigen::VectorXd e = eig.eigenvectors().col(col);
    Eigen::Index peak = 0;
    e.cwiseAbs().maxCoeff(&peak);
    if (e(peak) < 0.0) e = -e;
    const double lambda = std::max(eig.eigenvalues()(col), 0.0);
    axes.col(k) = std::sqrt(lambda) * e;
  }

  // Linear initialisation: w_j = mu + sum_k (2 c_jk / (m - 1) - 1) a_k, a grid over +-1 sd.
  const Eigen::MatrixXd coords = coordinate_table(shape);
  const double m1 = static_cast<double>(shape.side - 1);
  const Eigen::MatrixXd grid = (2.0 / m1) * coords.array() - 1.0;
  Codebook cb;
  cb.shape = shape;
  cb.weights = (grid * axes.transpose()).rowwise() + mean;
  return cb;
}

Codebook random_samples_init(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                             const LatticeShape& shape, Rng& rng) {
  const int nodes = node_count(shape);
  std::vector<Eigen::Index> perm = identity_order(samples.rows());
  shuffle(perm, rng);
  Codebook cb;
  cb.shape = shape;
  cb.weights.resize(nodes, samples.cols());
  for (int j = 0; j < nodes; ++j) {
    cb.weights.row(j) = samples.row(perm[static_cast<std::size_t>(j) % perm.size()]);
  }
  return cb;
}

Codebook initialise(const Eigen::Ref<const Eigen::MatrixXd>& samples, const LatticeShape& shape,
                    InitMethod init, Rng& rng) {
  switch (init) {
    case InitMethod::kLinearPca:
      return linear_pca_init(samples, shape);
    case InitMethod::kRandomSamples:
      return random_samples_init(samples, shape, rng);
  }
  throw std::invalid_argument("TrainConfig.init: unknown InitMethod");
}

// The mutable part of training, apart from the codebook being trained.
struct TrainState {
  Rng rng;
  std::vector<Eigen::Index> order;  // sample visiting order of the current epoch
  Eigen::MatrixXd coords;           // nodes x l lattice coordinates, lattice units
};

void report(const Codebook& cb, const Eigen::Ref<const Eigen::MatrixXd>& samples, int epoch,
            const TrainConfig& config, double alpha, double sigma,
            const EpochCallback& progress) {
  if (!progress) return;
  const Quality q = quality(cb, samples);
  EpochReport r;
  r.epoch = epoch;
  r.epochs = config.epochs;
  r.alpha = alpha;
  r.sigma = sigma;
  r.quantisation_error = q.quantisation_error;
  r.topographic_error = q.topographic_error;
  progress(r);
}

void train_online(Codebook& cb, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                  const TrainConfig& config, TrainState& state, const EpochCallback& progress) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index steps = static_cast<Eigen::Index>(config.epochs) * n;
  Eigen::RowVectorXd v(samples.cols());
  Eigen::VectorXd gain(cb.nodes());
  double alpha = config.alpha0;
  double sigma = config.sigma0;
  Eigen::Index t = 0;
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    shuffle(state.order, state.rng);
    for (const Eigen::Index i : state.order) {
      alpha = decay(config.alpha0, config.alpha1, t, steps);
      sigma = decay(config.sigma0, config.sigma1, t, steps);
      v = samples.row(i);
      const int c = nearest_row(cb.weights, v, cb.metric);
      // Gaussian neighbourhood times rate: g_j = alpha(t) exp(-|r_j - r_c|^2 / (2 sigma(t)^2)).
      const double inv_two_s2 = 1.0 / (2.0 * sigma * sigma);
      gain = (state.coords.rowwise() - state.coords.row(c)).rowwise().squaredNorm();
      gain = alpha * (-inv_two_s2 * gain.array()).exp();
      // Kohonen update: w_j += alpha(t) h_cj(t) (v - w_j) (coefficient-wise, so no aliasing).
      cb.weights -= gain.asDiagonal() * (cb.weights.rowwise() - v);
      ++t;
    }
    report(cb, samples, epoch, config, alpha, sigma, progress);
  }
}

void train_batch(Codebook& cb, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                 const TrainConfig& config, TrainState& state, const EpochCallback& progress) {
  const Eigen::Index n = samples.rows();
  const int nodes = cb.nodes();
  Eigen::VectorXd counts(nodes);
  Eigen::MatrixXd sums(nodes, samples.cols());
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    const double sigma = decay(config.sigma0, config.sigma1, epoch, config.epochs);
    // Voronoi sets of the current codebook: n_k = |{i : c(i) = k}|, S_k = sum_{c(i) = k} v_i.
    counts.setZero();
    sums.setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const int c = nearest_row(cb.weights, samples.row(i), cb.metric);
      counts(c) += 1.0;
      sums.row(c) += samples.row(i);
    }
    std::vector<int> occupied;
    for (int k = 0; k < nodes; ++k) {
      if (counts(k) > 0.0) occupied.push_back(k);
    }
    // Neighbourhood from every node to each occupied node: H_jk = exp(-|r_j - r_k|^2 / (2 s^2)).
    const double inv_two_s2 = 1.0 / (2.0 * sigma * sigma);
    Eigen::MatrixXd h(nodes, static_cast<Eigen::Index>(occupied.size()));
    for (Eigen::Index q = 0; q < h.cols(); ++q) {
      const int k = occupied[static_cast<std::size_t>(q)];
      h.col(q) = (state.coords.rowwise() - state.coords.row(k)).rowwise().squaredNorm();
    }
    h = (-inv_two_s2 * h.array()).exp();
    // Batch update: w_j = sum_k H_jk S_k / sum_k H_jk n_k (the neighbourhood-weighted mean).
    const Eigen::MatrixXd num = h * sums(occupied, Eigen::all);
    const Eigen::VectorXd den = h * counts(occupied);
    for (int j = 0; j < nodes; ++j) {
      if (den(j) > 0.0) cb.weights.row(j) = num.row(j) / den(j);  // else underflow: keep w_j
    }
    report(cb, samples, epoch, config, 0.0, sigma, progress);
  }
}

}  // namespace

TrainConfig train_config_defaults(const LatticeShape& shape) {
  TrainConfig c;
  c.rule = TrainRule::kOnline;
  c.epochs = 100;
  c.alpha0 = 0.5;
  c.alpha1 = 0.01;
  c.sigma0 = 0.5 * static_cast<double>(shape.side);
  c.sigma1 = 0.5;
  c.init = InitMethod::kLinearPca;
  c.seed = 1;
  return c;
}

void validate(const TrainConfig& config) {
  if (config.epochs < 1) {
    throw std::invalid_argument("TrainConfig.epochs must be >= 1 (got " +
                                std::to_string(config.epochs) + ")");
  }
  check_positive(config.alpha0, "alpha0");
  check_positive(config.alpha1, "alpha1");
  check_positive(config.sigma0, "sigma0");
  check_positive(config.sigma1, "sigma1");
  if (config.rule != TrainRule::kOnline && config.rule != TrainRule::kBatch) {
    throw std::invalid_argument("TrainConfig.rule: unknown TrainRule");
  }
  if (config.init != InitMethod::kLinearPca && config.init != InitMethod::kRandomSamples) {
    throw std::invalid_argument("TrainConfig.init: unknown InitMethod");
  }
}

double decay(double start, double end, Eigen::Index t, Eigen::Index steps) {
  // Exponential schedule: start (end / start)^(t / (T - 1)).
  if (steps <= 1) return start;
  const double frac = static_cast<double>(t) / static_cast<double>(steps - 1);
  return start * std::pow(end / start, frac);
}

Codebook initial_codebook(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                          const LatticeShape& shape, InitMethod init, std::uint64_t seed) {
  validate(shape);
  validate_samples(samples, "samples");
  Rng rng(seed);
  return initialise(samples, shape, init, rng);
}

Codebook train(const Eigen::Ref<const Eigen::MatrixXd>& samples, const LatticeShape& shape,
               const TrainConfig& config, const EpochCallback& progress) {
  validate(shape);
  validate(config);
  validate_samples(samples, "samples");
  TrainState state{Rng(config.seed), identity_order(samples.rows()), coordinate_table(shape)};
  Codebook cb = initialise(samples, shape, config.init, state.rng);
  cb.metric = config.metric;
  switch (config.rule) {
    case TrainRule::kOnline:
      train_online(cb, samples, config, state, progress);
      break;
    case TrainRule::kBatch:
      train_batch(cb, samples, config, state, progress);
      break;
  }
  return cb;
}

}  // namespace situated::som
