// The map_server files of a generated map: the PGM and YAML, and the round trip through
// workspace::load_workspace.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "mapgen_test_support.hpp"
#include "situated/mapgen/map_files.hpp"
#include "situated/mapgen/mapgen.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::mapgen {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(mapgen_files, PgmHeaderAndPixels) {
  const GeneratedMap m = generate_map(default_mapgen_config(), 3);
  const std::string pgm = pgm_bytes(m.grid);
  const std::string header = "P5\n" + std::to_string(m.grid.width) + " " + std::to_string(m.grid.height) + "\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  ASSERT_EQ(pgm.size(), header.size() + m.grid.data.size());
  // The image's first row is the grid's top row; free is 254, occupied 0.
  for (int x = 0; x < m.grid.width; ++x) {
    const auto top = static_cast<unsigned char>(pgm[header.size() + static_cast<size_t>(x)]);
    EXPECT_EQ(top, m.grid.at(x, m.grid.height - 1) == geometry::kCellFree ? 254 : 0);
  }
}

TEST(mapgen_files, RoundTripThroughLoadWorkspace) {
  const test::TempDir dir;
  for (MapSize size : {MapSize::kSmall, MapSize::kLarge}) {
    const GeneratedMap m = generate_map(mapgen_config(size), 11);
    const MapFiles f = write_map_files(m, dir.path(), "gen-" + to_string(size));
    EXPECT_EQ(f.yaml.filename(), "gen-" + to_string(size) + ".yaml");
    const workspace::Workspace ws = workspace::load_workspace(f.yaml.string());
    ASSERT_TRUE(ws.world.is_grid());
    const geometry::OccupancyGrid& g = ws.world.grid()->grid();
    EXPECT_EQ(g.width, m.grid.width);
    EXPECT_EQ(g.height, m.grid.height);
    EXPECT_DOUBLE_EQ(g.resolution, 0.05);
    EXPECT_DOUBLE_EQ(g.origin.x, 0.0);
    EXPECT_DOUBLE_EQ(g.origin.y, 0.0);
    EXPECT_DOUBLE_EQ(g.origin.theta, 0.0);
    EXPECT_EQ(g.data, m.grid.data) << "every cell comes back as it was";
    EXPECT_EQ(ws.name, "gen-" + to_string(size));
  }
}

TEST(mapgen_files, YamlCarriesTheStartPose) {
  const test::TempDir dir;
  const GeneratedMap m = generate_map(default_mapgen_config(), 5);
  const MapFiles f = write_map_files(m, dir.path(), "m");
  const std::string yaml = read_all(f.yaml);
  EXPECT_NE(yaml.find("image: m.pgm\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: trinary\n"), std::string::npos);
  const size_t at = yaml.find("start_pose: [");
  ASSERT_NE(at, std::string::npos) << yaml;
  double x = 0, y = 0, theta = 0;
  ASSERT_EQ(std::sscanf(yaml.c_str() + at, "start_pose: [%lf, %lf, %lf]", &x, &y, &theta), 3);
  EXPECT_NEAR(x, m.start.x, 1e-4);
  EXPECT_NEAR(y, m.start.y, 1e-4);
  EXPECT_NEAR(theta, m.start.theta, 1e-4);
  EXPECT_EQ(read_all(f.pgm), pgm_bytes(m.grid));
}

TEST(mapgen_files, UnwritableDirectoryIsNamed) {
  const GeneratedMap m = generate_map(default_mapgen_config(), 5);
  try {
    write_map_files(m, "/nonexistent/situated-mapgen", "m");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/situated-mapgen/m."), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace situated::mapgen
