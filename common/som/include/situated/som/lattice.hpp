// The lattice of a Kohonen map (section 3 of the paper): l dimensions with m nodes along each,
// m^l nodes in all (paper: l = 3, m = 6, 216 nodes). Pure math: Eigen and the standard library.
#pragma once

#include <Eigen/Core>

namespace situated::som {

// The shape of a hypercubic lattice.
struct LatticeShape {
  int dims = 3;  // l, lattice dimensions, >= 1 (paper: 3)
  int side = 6;  // m, nodes along each dimension, >= 2 (paper: 6)
};

// The paper's lattice: l = 3, m = 6.
LatticeShape lattice_shape_defaults();

// At most this many nodes (m^l): training touches every node for every sample.
inline constexpr int kMaxLatticeNodes = 1'000'000;

// Throws std::invalid_argument naming the field: dims < 1, side < 2, or side^dims above
// kMaxLatticeNodes.
void validate(const LatticeShape& shape);

// m^l. Validates the shape.
int node_count(const LatticeShape& shape);

// Nodes are numbered with axis 0 varying fastest: node = c_0 + c_1 m + c_2 m^2 + ...
// The integer lattice coordinates (each in 0..m-1) of a node; throws std::invalid_argument when
// node is outside 0..m^l-1.
Eigen::VectorXi coordinates(const LatticeShape& shape, int node);
// The node at integer lattice coordinates; throws std::invalid_argument when coords has not l
// entries or one is outside 0..m-1.
int node_index(const LatticeShape& shape, const Eigen::Ref<const Eigen::VectorXi>& coords);
// The coordinates of every node as a node_count x l matrix (row = node), in lattice units.
Eigen::MatrixXd coordinate_table(const LatticeShape& shape);

// Lattice distances between two nodes, in lattice units.
double squared_lattice_distance(const LatticeShape& shape, int a, int b);  // Euclidean, squared
int manhattan_distance(const LatticeShape& shape, int a, int b);           // sum |c_a - c_b|
int chebyshev_distance(const LatticeShape& shape, int a, int b);           // max |c_a - c_b|

// Which pairs of nodes count as lattice neighbours.
enum class Adjacency {
  kManhattan,  // differ by 1 along exactly one axis (2 l neighbours inside the lattice)
  kChebyshev,  // differ by at most 1 along every axis, diagonals included (3^l - 1 neighbours)
};

// True when a and b are distinct neighbours under the given adjacency.
bool adjacent(const LatticeShape& shape, int a, int b, Adjacency adjacency);

}  // namespace situated::som
