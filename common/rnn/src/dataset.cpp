#include "situated/rnn/dataset.hpp"

#include <stdexcept>

namespace situated::rnn {

void validate(const Dataset& data, const Sizes& sizes) {
  validate(sizes);
  if (data.p.rows() != sizes.p)
    throw std::invalid_argument("rnn::Dataset: p must have P rows");
  if (data.x.size() != data.p.cols())
    throw std::invalid_argument("rnn::Dataset: x must have one entry per column of p");
  if (!data.p.allFinite() || !data.x.allFinite())
    throw std::invalid_argument("rnn::Dataset: non-finite value");
}

}  // namespace situated::rnn
