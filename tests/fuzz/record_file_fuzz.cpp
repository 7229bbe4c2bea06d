// A record file's raw bytes. Whatever opening for appending accepts (after setting a torn tail
// aside) must read back whole, with the same records.
#include <cstdlib>
#include <cstdio>

#include "fuzz_input.hpp"
#include "situated/store/record_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::write_input("fuzz.rec", {data, size});
  store::ReadResult before;
  try {
    before = store::read_records(path);
  } catch (const store::StoreError&) {
    return 0;
  }
  try {
    store::RecordWriter writer(path);
  } catch (const store::StoreError&) {
    return 0;  // e.g. a torn tail that cannot be moved aside: nothing was changed
  }
  const store::ReadResult after = store::read_records(path);
  if (after.torn || after.records != before.records) {
    std::fprintf(stderr, "reopening changed the records or left a torn tail\n");
    std::abort();
  }
  return 0;
}
