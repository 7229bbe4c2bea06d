// The model trainer's dataset: records of fuzzed payloads (a DatasetHeader, then Samples).
#include "fuzz_input.hpp"
#include "situated/model_trainer/dataset_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::as_record_file({data, size});
  try {
    model_trainer::load_dataset(path);
  } catch (const model_trainer::DatasetError&) {
  }
  return 0;
}
