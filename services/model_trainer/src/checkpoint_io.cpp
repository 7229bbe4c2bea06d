#include "situated/model_trainer/checkpoint_io.hpp"

#include <cmath>

#include "learning.pb.h"
#include "situated/store/record_file.hpp"

namespace situated::model_trainer {

namespace {
constexpr const char* kFormat = "situated.model.v1";
}

void save_checkpoint(const std::string& path, const Checkpoint& c) {
  proto::ModelCheckpoint m;
  m.set_format(kFormat);
  m.set_p_dim(static_cast<uint32_t>(c.sizes.p));
  m.set_c_dim(static_cast<uint32_t>(c.sizes.c));
  m.set_hidden(static_cast<uint32_t>(c.sizes.hidden));
  for (Eigen::Index i = 0; i < c.params.size(); ++i) m.add_params(c.params[i]);
  for (Eigen::Index j = 0; j < c.c0.cols(); ++j)
    for (Eigen::Index i = 0; i < c.c0.rows(); ++i) m.add_c0(c.c0(i, j));
  m.set_train_mode(c.train_mode);
  m.set_iterations(c.iterations);
  m.set_restarts(c.restarts);
  m.set_train_seconds(c.train_seconds);
  m.set_request_id(c.request_id);
  m.set_last_request_id(c.last_request.id);
  m.set_last_request_samples(c.last_request.samples);
  m.set_mse_per_output_unit(c.mse_per_output_unit);
  m.set_samples(c.samples);
  m.set_seed(c.seed);
  m.set_version(c.version);
  m.set_codebook_version(c.codebook_version);
  try {
    store::write_single(path, m.SerializeAsString());
  } catch (const store::StoreError& e) {
    throw CheckpointError(e.what());
  }
}

Checkpoint load_checkpoint(const std::string& path) {
  std::string bytes;
  try {
    bytes = store::read_single(path);
  } catch (const store::StoreError& e) {
    throw CheckpointError(e.what());
  }
  proto::ModelCheckpoint m;
  if (!m.ParseFromString(bytes) || m.format() != kFormat)
    throw CheckpointError(path + ": not a " + std::string(kFormat) + " checkpoint");
  auto fail = [&](const std::string& field, const std::string& why) {
    throw CheckpointError(path + ": field '" + field + "' " + why);
  };
  Checkpoint c;
  c.sizes.p = static_cast<int>(m.p_dim());
  c.sizes.c = static_cast<int>(m.c_dim());
  c.sizes.hidden = static_cast<int>(m.hidden());
  if (m.p_dim() < 1 || m.p_dim() > 256) fail("p_dim", "must be 1..256");
  if (m.c_dim() < 1 || m.c_dim() > 256) fail("c_dim", "must be 1..256");
  if (m.hidden() < 1 || m.hidden() > 4096) fail("hidden", "must be 1..4096");
  const Eigen::Index expect = rnn::param_layout(c.sizes).size;
  if (m.params_size() != expect)
    fail("params", "has " + std::to_string(m.params_size()) + " values, the " + std::to_string(m.p_dim()) + "-" +
                       std::to_string(m.hidden()) + "-" + std::to_string(m.c_dim()) + " net needs " + std::to_string(expect));
  c.params.resize(expect);
  for (int i = 0; i < m.params_size(); ++i) {
    if (!std::isfinite(m.params(i))) fail("params", "holds NaN or infinity at index " + std::to_string(i));
    c.params[i] = m.params(i);
  }
  if (m.c0_size() % m.c_dim() != 0) fail("c0", "is not a whole number of contexts of " + std::to_string(m.c_dim()));
  c.c0.resize(m.c_dim(), m.c0_size() / m.c_dim());
  for (int k = 0; k < m.c0_size(); ++k) {
    if (!std::isfinite(m.c0(k))) fail("c0", "holds NaN or infinity");
    c.c0(k % m.c_dim(), k / m.c_dim()) = m.c0(k);
  }
  c.train_mode = m.train_mode();
  c.iterations = m.iterations();
  c.restarts = m.restarts();
  c.train_seconds = m.train_seconds();
  c.request_id = m.request_id();
  c.last_request = {m.last_request_id(), m.last_request_samples()};
  c.mse_per_output_unit = m.mse_per_output_unit();
  c.samples = m.samples();
  c.seed = m.seed();
  c.version = m.version();
  c.codebook_version = m.codebook_version();
  return c;
}

rnn::ForwardModel model_of(const Checkpoint& c) { return rnn::ForwardModel(c.sizes, c.params); }

}  // namespace situated::model_trainer
