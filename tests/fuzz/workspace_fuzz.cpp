// A polygon workspace (situated.proto.Workspace in protobuf text format).
#include "fuzz_input.hpp"
#include "situated/workspace/error.hpp"
#include "situated/workspace/workspace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::write_input("fuzz.workspace.txtpb", {data, size});
  try {
    workspace::load_workspace(path);
  } catch (const workspace::WorkspaceError&) {
  }
  return 0;
}
