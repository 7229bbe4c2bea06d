// A codebook file's payload (situated.proto.Codebook), framed with a valid CRC.
#include <string>

#include "fuzz_input.hpp"
#include "situated/kohonen_encoder/codebook_io.hpp"
#include "situated/store/record_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::scratch_path("codebook.bin");
  store::write_single(path, std::string(reinterpret_cast<const char*>(data), size));
  try {
    kohonen_encoder::load_codebook(path);
  } catch (const kohonen_encoder::CodebookError&) {
  }
  return 0;
}
