// ROS map_server maps (a YAML file plus a PGM or PNG image), loaded exactly as nav2's
// nav2_map_server/src/map_io.cpp (loadMapYaml, loadMapFromFile) defines them.
#pragma once

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/geometry/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace situated::workspace {

enum class MapMode { kTrinary, kScale, kRaw };

// The YAML's keys. All but `mode` are required, as in map_io.
struct MapServerParams {
  std::string image;              // path of the image, resolved against the YAML's directory
  double resolution = 0.0;        // m/cell
  geometry::Pose2 origin;         // m, m, rad: pose of the lower-left pixel's corner
  bool negate = false;            // true: dark pixels are free
  double occupied_thresh = 0.0;   // occupancy probability (0..1) above which a cell is occupied
  double free_thresh = 0.0;       // occupancy probability (0..1) below which a cell is free
  MapMode mode = MapMode::kTrinary;
};

// Pixels as GraphicsMagick (map_io's image library, 16-bit quantum build) hands them to map_io.
struct MapImage {
  int width = 0;                       // pixels
  int height = 0;                      // pixels
  int channels = 0;                    // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  bool has_alpha = false;              // the image has an alpha channel (GraphicsMagick "matte")
  std::vector<std::uint16_t> samples;  // quantum 0..65535 (8-bit v -> 257 v), top row first,
                                       // channels interleaved; alpha 65535 = opaque
};

// Parse and check the YAML. Throws WorkspaceError naming the file and field.
MapServerParams parse_map_server_yaml(const std::string& yaml_path);

// Read a PGM (P5 binary or P2 ASCII, '#' comments in the header, maxval 1..65535), a PPM (P6,
// P3) or a PNG (grey, grey + alpha, palette, RGB, RGBA; 1..16 bits; tRNS becomes alpha), chosen
// by the file's content. Throws WorkspaceError naming the file.
MapImage read_map_image(const std::string& image_path);

// map_io's loadMapFromFile conversion, pixel for pixel (rows flipped so data starts at the
// lower-left). Throws WorkspaceError if params are out of range.
geometry::OccupancyGrid image_to_grid(const MapImage& image, const MapServerParams& params);

// parse_map_server_yaml + read_map_image + image_to_grid.
geometry::OccupancyGrid load_map_server_yaml(const std::string& yaml_path);

}  // namespace situated::workspace
