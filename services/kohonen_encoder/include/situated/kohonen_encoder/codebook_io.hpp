#pragma once
// A Kohonen codebook on disk: situated.proto.Codebook (idl/learning.proto) in a CRC-checked
// single-record file (common/store), written atomically. Loading validates every field and
// names the file and the field in its error.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "situated/som/address.hpp"
#include "situated/som/codebook.hpp"

namespace situated::kohonen_encoder {

class CodebookError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StoredCodebook {
  som::Codebook codebook;
  som::AddressConfig address;
  double quantization_error = 0.0;  // m
  double topographic_error = 0.0;   // fraction
  uint32_t samples = 0;
  uint64_t seed = 0;
  uint32_t version = 0;
};

void save_codebook(const std::string& path, const StoredCodebook& c);
StoredCodebook load_codebook(const std::string& path);  // throws CodebookError

}  // namespace situated::kohonen_encoder
