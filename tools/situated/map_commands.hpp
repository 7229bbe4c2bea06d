#pragma once
// situated map show: a workspace as a nav_msgs/OccupancyGrid would hold it.
// situated map graph: the workspace's true topological graph, probed in the noise-free
// simulator (situated/graph/): the ground truth for evaluating planning.
namespace CLI { class App; }

namespace situated::tools {
// Adds `map show` and `map graph` (main.cpp calls this one).
void add_map_show_command(CLI::App& map);
void add_map_graph_command(CLI::App& map);
}  // namespace situated::tools
