// Workspaces: the world the simulated robot lives in, from a map_server map or a polygon file.
#pragma once

#include "situated/geometry/grid_world.hpp"
#include "situated/geometry/types.hpp"
#include "situated/geometry/world.hpp"
#include "situated/workspace/error.hpp"

#include <nlohmann/json_fwd.hpp>  // callers of occupancy_json include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace situated::proto {
class Workspace;
}

namespace situated::workspace {

struct WorkspaceLoadConfig {
  // A polygon workspace's start pose must be at least this far from every wall, m.
  double start_clearance_m = 0.0;
  // How grid maps' cells turn into walls.
  geometry::GridWorldConfig grid;
};

// start_clearance_m 0.2: the radius of the simulated robot (the paper's YAMABICO, ~0.4 m wide).
WorkspaceLoadConfig workspace_load_config_defaults();

struct Workspace {
  std::string name;                    // polygon files: `name`, else the file name's stem
  std::string description;             // polygon files: `description`; maps: empty
  geometry::World world;               // no temporary obstacles when loaded
  std::optional<geometry::Pose2> start;  // polygon files always; map_server maps never
  std::string source_path;             // the file it was loaded from
};

// Load by extension: .yaml / .yml as a map_server map, .txtpb as a polygon workspace
// (situated.proto.Workspace in protobuf text format). Throws WorkspaceError naming the file and
// the field for malformed input.
Workspace load_workspace(const std::string& path,
                         const WorkspaceLoadConfig& config = workspace_load_config_defaults());

// A polygon workspace from a parsed message; `source` names it in error messages.
Workspace workspace_from_proto(const proto::Workspace& message, const std::string& source,
                               const WorkspaceLoadConfig& config = workspace_load_config_defaults());

// The file for a workspace name or path: an existing file as given, else the first of
// <dir>/<name>.workspace.txtpb, <dir>/<name>.yaml, <dir>/<name>.yml over search_dirs in order
// (so "paper-room" finds deploy/workspaces/paper-room.workspace.txtpb). Throws WorkspaceError
// listing what was tried and the names available.
std::filesystem::path resolve_workspace(const std::string& name_or_path,
                                        const std::vector<std::filesystem::path>& search_dirs);

// Where workspace names are looked up, in order: each directory of $SITUATED_WORKSPACE_PATH
// (colon-separated) if set, ./deploy/workspaces, and the source tree's deploy/workspaces (fixed
// at build time, so binaries in build/*/bin find the shipped workspaces from any directory).
std::vector<std::filesystem::path> default_search_dirs();

// Workspace names (as resolve_workspace accepts them) found in the directories, sorted.
std::vector<std::string> list_workspaces(const std::vector<std::filesystem::path>& search_dirs);

// The static map as a nav_msgs/OccupancyGrid holds it: {width, height, resolution,
// origin: [x, y, yaw], data: [...]}, data row-major from the lower-left cell, -1/0/100 and scale
// values. Grid workspaces give their cells unchanged; polygon workspaces are rasterised at
// resolution_for_polygons (m/cell) with a two-cell margin. Temporary obstacles are not included.
nlohmann::json occupancy_json(const Workspace& workspace, double resolution_for_polygons);

}  // namespace situated::workspace
