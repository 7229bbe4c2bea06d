#pragma once
// A generated map as a ROS map_server map: <stem>.yaml + <stem>.pgm (trinary, free 254,
// occupied 0), what workspace::load_workspace reads. The YAML also carries `start_pose`, which
// map_server and load_workspace ignore.
#include <filesystem>
#include <string>

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen {

// The PGM (P5, maxval 255, top row first): cells below 65 white (254), others black (0).
std::string pgm_bytes(const geometry::OccupancyGrid& grid);
// The YAML naming image_file (relative to the YAML's directory).
std::string map_yaml(const GeneratedMap& map, const std::string& image_file);

struct MapFiles {
  std::filesystem::path yaml;
  std::filesystem::path pgm;
};
// Writes dir/<stem>.yaml and dir/<stem>.pgm; dir must exist. Throws std::runtime_error naming
// the file that cannot be written.
MapFiles write_map_files(const GeneratedMap& map, const std::filesystem::path& dir, const std::string& stem);

}  // namespace situated::mapgen
