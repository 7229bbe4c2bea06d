#include "map_commands.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <memory>
#include <iostream>

#include "command.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace {
struct MapShowOptions {
  std::string workspace;
  std::string json_path;
  double resolution = 0.05;  // m per cell for polygon workspaces
};

int run_map_show(const MapShowOptions& o) {
  const auto path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs());
  const workspace::Workspace ws = workspace::load_workspace(path.string());
  const nlohmann::json j = workspace::occupancy_json(ws, o.resolution);
  if (o.json_path.empty() || o.json_path == "-") {
    std::cout << j.dump() << "\n";
  } else {
    std::ofstream f(o.json_path);
    if (!f) throw std::runtime_error("cannot write " + o.json_path);
    f << j.dump() << "\n";
  }
  std::cerr << ws.name << ": " << j["width"] << " x " << j["height"] << " cells at " << j["resolution"] << " m, origin "
            << j["origin"].dump() << (ws.start ? ", has a start pose" : ", no start pose") << "\n";
  return 0;
}
}  // namespace

void add_map_show_command(CLI::App& map) {
  auto o = std::make_shared<MapShowOptions>();  // owned by the action below, which the app keeps
  CLI::App* c = map.add_subcommand("show", "write a workspace as nav_msgs/OccupancyGrid JSON (width, height, resolution, origin, data)");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--json", o->json_path, "output file ('-' or none: stdout)");
  c->add_option("--resolution", o->resolution, "m per cell when rasterising a polygon workspace")->capture_default_str();
  set_action(*c, [o] { return run_map_show(*o); });
}

}  // namespace situated::tools
