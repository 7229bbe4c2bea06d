// Off-line self-organisation of a Kohonen map (Kohonen 1982; section 3 of the paper) on the
// range profiles collected so far. Seeded: the same samples and config give the same codebook,
// bit for bit, on every platform (situated::Rng).
#pragma once

#include "situated/som/codebook.hpp"
#include "situated/som/lattice.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>

namespace situated::som {

enum class TrainRule {
  kOnline,  // one sample at a time: w_j += alpha(t) h_cj(t) (v - w_j), t = 0..epochs*N-1
  kBatch,   // per epoch: w_j = sum_i h_c(i)j v_i / sum_i h_c(i)j (no learning rate)
};

enum class InitMethod {
  kLinearPca,      // a regular grid over the first l principal components: +-1 standard
                   // deviation along each, lattice axis k on component k (deterministic)
  kRandomSamples,  // node j = sample perm[j mod N], perm a seeded shuffle of the samples
};

struct TrainConfig {
  TrainRule rule = TrainRule::kOnline;
  int epochs = 100;              // passes over the sample set, >= 1
  double alpha0 = 0.5;           // learning rate at the first step (online rule), > 0
  double alpha1 = 0.01;          // learning rate at the last step (online rule), > 0
  double sigma0 = 3.0;           // lattice units, neighbourhood width at the start, > 0 (m/2)
  double sigma1 = 0.5;           // lattice units, neighbourhood width at the end, > 0
  InitMethod init = InitMethod::kLinearPca;
  std::uint64_t seed = 1;        // drives the random initialisation and the per-epoch shuffle
  Metric metric = Metric::kEuclidean;  // distance of the winner search (paper: Euclidean), kept in
                                       // the codebook; the update moves w_j towards v either way
};

// Defaults for a lattice: online rule, 100 epochs, alpha 0.5 -> 0.01, sigma m/2 -> 0.5, linear
// PCA initialisation, seed 1. Measured with tests/common/som/som_measure.cpp on the 3 x 6 lattice,
// 400 branch/terminal profiles of a paper-room wander (50-300 for training, the rest held out,
// 3-5 seeds), and on synthetic noisy clusters:
// - epochs: held-out quantisation error falls ~15-20% per doubling beyond 50 epochs (193
//   samples: 0.24, 0.21, 0.17 m at 50, 100, 200), topographic error stays 0.06-0.14 without a
//   trend; on noisy clusters more epochs fit the noise (held-out TE 0.20 -> 0.30 from 50 to
//   200). 100 epochs of 200-300 samples take 0.1-0.3 s in a release build.
// - alpha1 0.01: 0.05 lowers held-out QE by ~30% but doubles held-out TE with 50-200 samples
//   (0.07-0.10 -> 0.15-0.17); 0.001 freezes the map early (QE 0.29 vs 0.17). alpha0 matters
//   little (0.1-0.9: QE 0.16-0.18).
// - sigma1 0.5 (neighbours at weight exp(-2) = 0.14 at the end): 0.75 lowers TE by 0.01-0.06
//   for ~50% higher QE, 0.25 raises TE to 0.13-0.26. sigma0 m/2 unfolds a map from any
//   initialisation (the PCA grid alone would also do with sigma0 = 1).
// The batch rule converges in 25-50 epochs, 2-5x faster, lower QE (held-out 0.09-0.12 m), similar
// TE on the profiles, but higher held-out TE on noisy clusters (0.32-0.41 against 0.20-0.25).
TrainConfig train_config_defaults(const LatticeShape& shape = lattice_shape_defaults());

// Throws std::invalid_argument naming the field for epochs < 1 or a rate or width that is not
// positive and finite.
void validate(const TrainConfig& config);

// The schedules: alpha(t) = alpha0 (alpha1 / alpha0)^(t / (T - 1)), likewise sigma; t is the
// step (online, T = epochs * N) or the epoch (batch, T = epochs); t / (T - 1) = 0 when T = 1.
double decay(double start, double end, Eigen::Index t, Eigen::Index steps);

// After each epoch, to watch the training.
struct EpochReport {
  int epoch = 0;                    // 0-based epoch just finished
  int epochs = 0;                   // of this many
  double alpha = 0.0;               // learning rate at the epoch's last step (0 for batch)
  double sigma = 0.0;               // lattice units, neighbourhood width at its last step
  double quantisation_error = 0.0;  // input units, on the training samples after the epoch
  double topographic_error = 0.0;   // fraction, on the training samples after the epoch
};
using EpochCallback = std::function<void(const EpochReport&)>;

// The initial codebook alone: exactly what train() with this init and seed starts from.
Codebook initial_codebook(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                          const LatticeShape& shape, InitMethod init, std::uint64_t seed);

// Trains a map on samples (N x D, one sample per row, N >= 1, all finite). Throws
// std::invalid_argument naming the field for a bad shape, config or sample set. The progress
// callback, when given, costs an extra pass over the samples per epoch for the errors.
Codebook train(const Eigen::Ref<const Eigen::MatrixXd>& samples, const LatticeShape& shape,
               const TrainConfig& config, const EpochCallback& progress = {});

}  // namespace situated::som
