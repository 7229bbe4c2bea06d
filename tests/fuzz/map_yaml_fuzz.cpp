// A map_server YAML next to a small valid image: every key, value and YAML construct.
#include <string_view>

#include "fuzz_input.hpp"
#include "situated/workspace/error.hpp"
#include "situated/workspace/map_server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  static const bool image_written = [] {
    constexpr std::string_view pgm = "P5 4 3 255\n\xff\x00\xff\xcd\x00\xff\x00\xcd\xff\xff\x00\x00";
    fuzz::write_input("map.pgm", {reinterpret_cast<const uint8_t*>(pgm.data()), pgm.size()});
    return true;
  }();
  (void)image_written;
  const std::string path = fuzz::write_input("map.yaml", {data, size});
  try {
    workspace::load_map_server_yaml(path);
  } catch (const workspace::WorkspaceError&) {
  }
  return 0;
}
