#include "situated/som/lattice.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace situated::som {
namespace {

void check_node(const LatticeShape& shape, int node, const char* what) {
  const int n = node_count(shape);
  if (node < 0 || node >= n) {
    throw std::invalid_argument(std::string(what) + ": node " + std::to_string(node) +
                                " outside 0.." + std::to_string(n - 1));
  }
}

}  // namespace

LatticeShape lattice_shape_defaults() { return LatticeShape{3, 6}; }

void validate(const LatticeShape& shape) {
  if (shape.dims < 1) {
    throw std::invalid_argument("LatticeShape.dims must be >= 1 (got " +
                                std::to_string(shape.dims) + ")");
  }
  if (shape.side < 2) {
    throw std::invalid_argument("LatticeShape.side must be >= 2 (got " +
                                std::to_string(shape.side) + ")");
  }
  long long n = 1;
  for (int k = 0; k < shape.dims; ++k) {
    n *= shape.side;
    if (n > kMaxLatticeNodes) {
      throw std::invalid_argument("LatticeShape: side^dims = " + std::to_string(shape.side) +
                                  "^" + std::to_string(shape.dims) + " exceeds " +
                                  std::to_string(kMaxLatticeNodes) + " nodes");
    }
  }
}

int node_count(const LatticeShape& shape) {
  validate(shape);
  int n = 1;
  for (int k = 0; k < shape.dims; ++k) n *= shape.side;
  return n;
}

Eigen::VectorXi coordinates(const LatticeShape& shape, int node) {
  check_node(shape, node, "coordinates");
  // Mixed-radix digits of the node index, axis 0 least significant.
  Eigen::VectorXi c(shape.dims);
  for (int k = 0; k < shape.dims; ++k) {
    c(k) = node % shape.side;
    node /= shape.side;
  }
  return c;
}

int node_index(const LatticeShape& shape, const Eigen::Ref<const Eigen::VectorXi>& coords) {
  validate(shape);
  if (coords.size() != shape.dims) {
    throw std::invalid_argument("node_index: coords has " + std::to_string(coords.size()) +
                                " entries, LatticeShape.dims is " + std::to_string(shape.dims));
  }
  // node = sum_k c_k m^k, evaluated by Horner's rule from the most significant axis.
  int node = 0;
  for (int k = shape.dims - 1; k >= 0; --k) {
    const int c = coords(k);
    if (c < 0 || c >= shape.side) {
      throw std::invalid_argument("node_index: coords(" + std::to_string(k) + ") = " +
                                  std::to_string(c) + " outside 0.." +
                                  std::to_string(shape.side - 1));
    }
    node = node * shape.side + c;
  }
  return node;
}

Eigen::MatrixXd coordinate_table(const LatticeShape& shape) {
  const int n = node_count(shape);
  Eigen::MatrixXd table(n, shape.dims);
  for (int j = 0; j < n; ++j) table.row(j) = coordinates(shape, j).cast<double>().transpose();
  return table;
}

double squared_lattice_distance(const LatticeShape& shape, int a, int b) {
  const Eigen::VectorXi d = coordinates(shape, a) - coordinates(shape, b);
  return static_cast<double>(d.squaredNorm());
}

int manhattan_distance(const LatticeShape& shape, int a, int b) {
  const Eigen::VectorXi d = coordinates(shape, a) - coordinates(shape, b);
  return d.cwiseAbs().sum();
}

int chebyshev_distance(const LatticeShape& shape, int a, int b) {
  const Eigen::VectorXi d = coordinates(shape, a) - coordinates(shape, b);
  return d.cwiseAbs().maxCoeff();
}

bool adjacent(const LatticeShape& shape, int a, int b, Adjacency adjacency) {
  switch (adjacency) {
    case Adjacency::kManhattan:
      return manhattan_distance(shape, a, b) == 1;
    case Adjacency::kChebyshev:
      return chebyshev_distance(shape, a, b) == 1;
  }
  throw std::invalid_argument("adjacent: unknown Adjacency");
}

}  // namespace situated::som
