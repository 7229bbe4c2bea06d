// The output of the Kohonen map: the winner's lattice address, scaled into the range a sigmoid
// unit of the RNN can produce, and back from an address to the nearest node (goal handling).
#pragma once

#include "situated/som/codebook.hpp"
#include "situated/som/lattice.hpp"

#include <Eigen/Core>

namespace situated::som {

// Lattice coordinate k in 0..m-1 maps to lo + (hi - lo) k / (m - 1) on every axis.
struct AddressConfig {
  double lo = 0.1;  // address of coordinate 0; inside (0, 1) so a sigmoid output can reach it
  double hi = 0.9;  // address of coordinate m - 1; > lo
};

// lo 0.1, hi 0.9: a logistic unit reaches them at net input -+2.2, far from saturation.
AddressConfig address_config_defaults();

// Throws std::invalid_argument naming the field unless lo and hi are finite and lo < hi.
void validate(const AddressConfig& config);

// The address (l values) of a node.
Eigen::VectorXd node_address(const LatticeShape& shape, int node,
                             const AddressConfig& config = address_config_defaults());

// The address of the winner for v: the map's output p^r.
Eigen::VectorXd address(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v,
                        const AddressConfig& config = address_config_defaults());

// A soft address (beyond the paper): the mean of the nodes' addresses weighted by
// exp(-(d_j^2 - d_min^2) / (2 width^2)), d_j the distance from v to node j's reference vector.
// A profile halfway between two nodes gets an address between theirs instead of jumping from
// one to the other between visits; width -> 0 gives the winner's address. width in input units
// (m for range profiles), > 0; throws std::invalid_argument otherwise.
Eigen::VectorXd soft_address(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& v, double width,
                             const AddressConfig& config = address_config_defaults());

// The node whose address is nearest (Euclidean) to a: each axis rounded to the nearest lattice
// coordinate (halves away from zero), clamped to 0..m-1, so any finite a has an answer (an RNN
// prediction need not sit on the grid). Throws std::invalid_argument for a size mismatch or a
// NaN/infinite entry.
int nearest_node(const LatticeShape& shape, const Eigen::Ref<const Eigen::VectorXd>& a,
                 const AddressConfig& config = address_config_defaults());

// The reference vector (a prototype range profile) of the node nearest to address a.
Eigen::VectorXd decode(const Codebook& codebook, const Eigen::Ref<const Eigen::VectorXd>& a,
                       const AddressConfig& config = address_config_defaults());

}  // namespace situated::som
