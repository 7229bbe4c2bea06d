#pragma once
// The forward model of a /model message, at the service edge (the rnn kernel knows no DDS).
#include <Eigen/Core>

#include <stdexcept>

#include "situated/msgs/types.hpp"
#include "situated/rnn/model.hpp"

namespace situated::msgs {

// Throws std::invalid_argument for bad sizes, a parameter count that does not fit them, or a
// NaN / infinite weight.
inline rnn::ForwardModel forward_model(const Model& m) {
  const rnn::Sizes s{static_cast<int>(m.p_dim), static_cast<int>(m.c_dim), static_cast<int>(m.hidden)};
  Eigen::VectorXd params(m.params._length);
  for (uint32_t i = 0; i < m.params._length; ++i) params[i] = m.params._buffer[i];
  if (!params.allFinite()) throw std::invalid_argument("NaN or infinity in params");
  return rnn::ForwardModel(s, std::move(params));
}

}  // namespace situated::msgs
