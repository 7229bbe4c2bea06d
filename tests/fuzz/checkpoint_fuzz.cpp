// A checkpoint file's payload (situated.proto.ModelCheckpoint), framed with a valid CRC; an
// accepted checkpoint must also make a model.
#include <string>

#include "fuzz_input.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/store/record_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::scratch_path("checkpoint.bin");
  store::write_single(path, std::string(reinterpret_cast<const char*>(data), size));
  try {
    model_trainer::model_of(model_trainer::load_checkpoint(path));
  } catch (const model_trainer::CheckpointError&) {
  }
  return 0;
}
