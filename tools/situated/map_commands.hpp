#pragma once
// situated map show: a workspace as a nav_msgs/OccupancyGrid would hold it.
namespace CLI { class App; }

namespace situated::tools {
void add_map_show_command(CLI::App& map);
}  // namespace situated::tools
