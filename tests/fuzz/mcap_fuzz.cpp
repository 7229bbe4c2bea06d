// An MCAP recording: open (magic, header, footer, summary), then every message in file order.
#include "fuzz_input.hpp"
#include "situated/mcap/mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::write_input("fuzz.mcap", {data, size});
  try {
    mcap::Reader reader(path);
    mcap::Message m;
    while (reader.next(m)) {
    }
  } catch (const mcap::FormatError&) {
  }
  return 0;
}
