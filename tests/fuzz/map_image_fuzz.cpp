// A map image (PGM, PPM or PNG by content) and its conversion to an occupancy grid.
#include "fuzz_input.hpp"
#include "situated/workspace/error.hpp"
#include "situated/workspace/map_server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const std::string path = fuzz::write_input("map.image", {data, size});
  workspace::MapServerParams params;
  params.image = path;
  params.resolution = 0.05;
  params.occupied_thresh = 0.65;
  params.free_thresh = 0.196;
  try {
    for (workspace::MapMode mode : {workspace::MapMode::kTrinary, workspace::MapMode::kScale, workspace::MapMode::kRaw}) {
      params.mode = mode;
      workspace::image_to_grid(workspace::read_map_image(path), params);
    }
  } catch (const workspace::WorkspaceError&) {
  }
  return 0;
}
