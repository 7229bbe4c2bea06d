#include "situated/mapgen/map_files.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace situated::mapgen {
namespace {

// map_server's trinary reading of a grey pixel p is occupancy (255 - p) / 255: 254 is 0.004
// (free, below free_thresh 0.25) and 0 is 1.0 (occupied, above occupied_thresh 0.65).
constexpr unsigned char kFreePixel = 254;
constexpr unsigned char kOccupiedPixel = 0;
constexpr int kSolidFrom = 65;  // GridWorld's default occupied threshold

std::string fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::string pgm_bytes(const geometry::OccupancyGrid& grid) {
  std::string s = "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  s.reserve(s.size() + grid.data.size());
  // The image's top row is the grid's highest row.
  for (int y = grid.height - 1; y >= 0; --y)
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.at(x, y);
      s.push_back(static_cast<char>(v >= 0 && v < kSolidFrom ? kFreePixel : kOccupiedPixel));
    }
  return s;
}

std::string map_yaml(const GeneratedMap& map, const std::string& image_file) {
  const geometry::OccupancyGrid& g = map.grid;
  const geometry::Pose2& s = map.start;
  return "# situated_mapgen, seed " + std::to_string(map.seed) + " (tools/mapgen/README.md)\n"
         "image: " + image_file + "\n"
         "mode: trinary\n"
         "resolution: " + fixed(g.resolution) + "\n"
         "origin: [" + fixed(g.origin.x) + ", " + fixed(g.origin.y) + ", " + fixed(g.origin.theta) + "]\n"
         "negate: 0\n"
         "occupied_thresh: 0.65\n"
         "free_thresh: 0.25\n"
         "# m, m, rad: a start in the middle of a corridor (not a map_server key)\n"
         "start_pose: [" + fixed(s.x) + ", " + fixed(s.y) + ", " + fixed(s.theta) + "]\n";
}

MapFiles write_map_files(const GeneratedMap& map, const std::filesystem::path& dir, const std::string& stem) {
  MapFiles f{dir / (stem + ".yaml"), dir / (stem + ".pgm")};
  write_file(f.pgm, pgm_bytes(map.grid));
  write_file(f.yaml, map_yaml(map, f.pgm.filename().string()));
  return f;
}

}  // namespace situated::mapgen
