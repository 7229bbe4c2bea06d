#include "situated/kohonen_encoder/codebook_io.hpp"

#include <cmath>

#include "learning.pb.h"
#include "situated/som/lattice.hpp"
#include "situated/store/record_file.hpp"

namespace situated::kohonen_encoder {

void save_codebook(const std::string& path, const StoredCodebook& c) {
  som::validate(c.codebook);
  proto::Codebook m;
  m.set_dims(static_cast<uint32_t>(c.codebook.shape.dims));
  m.set_side(static_cast<uint32_t>(c.codebook.shape.side));
  m.set_input_dim(static_cast<uint32_t>(c.codebook.dimension()));
  for (Eigen::Index j = 0; j < c.codebook.weights.rows(); ++j)
    for (Eigen::Index k = 0; k < c.codebook.weights.cols(); ++k) m.add_weights(c.codebook.weights(j, k));
  m.set_address_lo(c.address.lo);
  m.set_address_hi(c.address.hi);
  m.set_manhattan(c.codebook.metric == som::Metric::kManhattan);
  m.set_quantization_error(c.quantization_error);
  m.set_topographic_error(c.topographic_error);
  m.set_samples(c.samples);
  m.set_seed(c.seed);
  m.set_version(c.version);
  std::string bytes;
  if (!m.SerializeToString(&bytes)) throw CodebookError(path + ": cannot serialise the codebook");
  try {
    store::write_single(path, bytes);
  } catch (const store::StoreError& e) {
    throw CodebookError(e.what());
  }
}

StoredCodebook load_codebook(const std::string& path) {
  std::string bytes;
  try {
    bytes = store::read_single(path);
  } catch (const store::StoreError& e) {
    throw CodebookError(e.what());
  }
  proto::Codebook m;
  if (!m.ParseFromString(bytes)) throw CodebookError(path + ": not a situated.proto.Codebook");
  auto fail = [&](const std::string& field, const std::string& why) {
    throw CodebookError(path + ": field '" + field + "' " + why);
  };
  if (m.dims() < 1 || m.dims() > 6) fail("dims", "must be 1..6, got " + std::to_string(m.dims()));
  if (m.side() < 2 || m.side() > 64) fail("side", "must be 2..64, got " + std::to_string(m.side()));
  if (m.input_dim() < 1) fail("input_dim", "must be >= 1");
  StoredCodebook c;
  c.codebook.shape.dims = static_cast<int>(m.dims());
  c.codebook.shape.side = static_cast<int>(m.side());
  int nodes = 0;
  try {
    nodes = som::node_count(c.codebook.shape);
  } catch (const std::invalid_argument& e) {
    fail("side/dims", e.what());
  }
  const size_t expect = static_cast<size_t>(nodes) * m.input_dim();
  if (static_cast<size_t>(m.weights_size()) != expect)
    fail("weights", "has " + std::to_string(m.weights_size()) + " values, side^dims * input_dim = " + std::to_string(expect));
  c.codebook.weights.resize(nodes, m.input_dim());
  for (int j = 0; j < nodes; ++j)
    for (uint32_t k = 0; k < m.input_dim(); ++k) {
      const double w = m.weights(static_cast<int>(static_cast<size_t>(j) * m.input_dim() + k));
      if (!std::isfinite(w)) fail("weights", "holds NaN or infinity at node " + std::to_string(j));
      c.codebook.weights(j, k) = w;
    }
  if (!(std::isfinite(m.address_lo()) && std::isfinite(m.address_hi()) && m.address_lo() < m.address_hi()))
    fail("address_lo/address_hi", "must be finite with lo < hi");
  c.address.lo = m.address_lo();
  c.address.hi = m.address_hi();
  c.codebook.metric = m.manhattan() ? som::Metric::kManhattan : som::Metric::kEuclidean;
  c.quantization_error = m.quantization_error();
  c.topographic_error = m.topographic_error();
  c.samples = m.samples();
  c.seed = m.seed();
  c.version = m.version();
  return c;
}

}  // namespace situated::kohonen_encoder
