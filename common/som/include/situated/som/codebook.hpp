// The trained Kohonen map as a constant model: the lattice and one reference vector per node.
// Finding the winner (best-matching unit) and measuring the quality of a map.
#pragma once

#include "situated/som/lattice.hpp"

#include <Eigen/Core>

namespace situated::som {

// Samples are passed as an N x D matrix, one sample (e.g. a 24-value range profile, m) per row.

// The distance of the winner search. Euclidean is Kohonen's and the paper's. Manhattan (L1,
// beyond the paper) lets one beam that jumps between visits of a place (a door frame at the end
// of the arc returns the frame or the room behind it) weigh less against differences spread
// over many beams (docs/LEARNING.md).
enum class Metric { kEuclidean, kManhattan };

// The model. Training state (rates, neighbourhood width, generator) lives in train() only.
struct Codebook {
  LatticeShape shape;       // the lattice the nodes sit on
  Eigen::MatrixXd weights;  // node_count(shape) x D, row j = reference vector w_j, input units
  Metric metric = Metric::kEuclidean;  // of the winner search: the one the map was trained with

  int nodes() const { return static_cast<int>(weights.rows()); }
  Eigen::Index dimension() const { return weights.cols(); }  // D
};

// Throws std::invalid_argument naming the field: a bad shape, weights rows != node_count(shape),
// D < 1, or a NaN/infinite weight.
void validate(const Codebook& codebook);

// Throws std::invalid_argument naming `what`: no rows ("empty sample set"), no columns, or a
// NaN/infinite value (with its row and column). dimension >= 0 also requires that many columns.
void validate_samples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const char* what,
                      Eigen::Index dimension = -1);

// The winner: the node whose reference vector is nearest to v under the codebook's metric; ties
// go to the lower index. Throws std::invalid_argument for a size mismatch or a NaN/infinite entry
// in v. (best_two and the quality measures below are Euclidean whatever the metric.)
int winner(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v);

// Index of the row of weights nearest to v under metric, ties to the lower index; no checks
// (the inner loop of training).
int nearest_row(const Eigen::Ref<const Eigen::MatrixXd>& weights, const Eigen::Ref<const Eigen::RowVectorXd>& v,
                Metric metric);

// The best and second-best matching units and their Euclidean distances (input units).
struct BestTwo {
  int first = 0;
  int second = 0;
  double first_distance = 0.0;
  double second_distance = 0.0;
};
BestTwo best_two(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v);

// Mean Euclidean distance from each sample to its winner, input units.
double quantisation_error(const Codebook& codebook,
                          const Eigen::Ref<const Eigen::MatrixXd>& samples);

// Fraction of samples whose best and second-best matching units are not lattice neighbours
// (Kiviluoto 1996). Default kManhattan: neighbours differ by one step along one axis, the
// 4-neighbourhood of the SOM Toolbox's rectangular lattice. It matches the Euclidean lattice
// distance of the training neighbourhood (a diagonal neighbour is sqrt(2) or sqrt(3) steps
// away) and is the stricter measure; kChebyshev also accepts diagonals.
double topographic_error(const Codebook& codebook,
                         const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         Adjacency adjacency = Adjacency::kManhattan);

struct Quality {
  double quantisation_error = 0.0;  // input units, mean distance to the winner
  double topographic_error = 0.0;   // fraction in [0, 1]
};
// Both measures in one pass over the samples.
Quality quality(const Codebook& codebook, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                Adjacency adjacency = Adjacency::kManhattan);

}  // namespace situated::som
