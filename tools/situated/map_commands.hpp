#pragma once
// situated map show: a workspace as a nav_msgs/OccupancyGrid would hold it.
// situated map graph: the workspace's true topological graph, probed in the noise-free
// simulator (situated/graph/): the ground truth for evaluating planning.
// situated map generate: seeded random workspaces as map_server maps (situated/mapgen/).
// situated map wander-check: generated maps wandered by the body chain, counting stuck runs and
// collisions.
namespace CLI { class App; }

namespace situated::tools {
// Adds `map show`, `map graph`, `map generate` and `map wander-check` (main.cpp calls this one).
void add_map_show_command(CLI::App& map);
void add_map_graph_command(CLI::App& map);
void add_map_generate_command(CLI::App& map);
void add_map_wander_check_command(CLI::App& map);
}  // namespace situated::tools
