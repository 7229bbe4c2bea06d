// The generator's configuration: the sizes, and validate() naming the offending field.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen {
namespace {

// The message of the std::invalid_argument that validate() throws, or "" when it passes.
std::string validation_error(const MapgenConfig& cfg) {
  try {
    validate(cfg);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(mapgen_config, DefaultsAndSizesValidate) {
  EXPECT_EQ(validation_error(default_mapgen_config()), "");
  for (MapSize s : {MapSize::kSmall, MapSize::kMedium, MapSize::kLarge}) EXPECT_EQ(validation_error(mapgen_config(s)), "") << to_string(s);
  const MapgenConfig small = mapgen_config(MapSize::kSmall);
  EXPECT_EQ(small.blocks_x, default_mapgen_config().blocks_x);
  EXPECT_EQ(small.block_max_m, default_mapgen_config().block_max_m);
  EXPECT_GT(mapgen_config(MapSize::kMedium).blocks_x, small.blocks_x);
  EXPECT_GT(mapgen_config(MapSize::kLarge).block_min_m, mapgen_config(MapSize::kMedium).block_max_m);
  EXPECT_EQ(small.corridor_min_m, 0.8);
  EXPECT_EQ(small.corridor_max_m, 1.4);
  EXPECT_EQ(mapgen_config(MapSize::kMedium).corridor_max_m, 2.0);
  EXPECT_EQ(mapgen_config(MapSize::kLarge).corridor_max_m, 2.0);
}

TEST(mapgen_config, SizeNames) {
  for (MapSize s : {MapSize::kSmall, MapSize::kMedium, MapSize::kLarge}) EXPECT_EQ(parse_map_size(to_string(s)), s);
  try {
    parse_map_size("huge");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("huge"), std::string::npos) << e.what();
  }
}

struct BadField {
  const char* field;
  std::function<void(MapgenConfig&)> spoil;
};

TEST(mapgen_config, ValidateNamesTheField) {
  const std::vector<BadField> cases = {
      {"resolution_m", [](MapgenConfig& c) { c.resolution_m = 0.0; }},
      {"min_width_m", [](MapgenConfig& c) { c.min_width_m = 0.1; }},
      {"border_m", [](MapgenConfig& c) { c.border_m = 0.0; }},
      {"blocks_x", [](MapgenConfig& c) { c.blocks_x = 0; }},
      {"blocks_y", [](MapgenConfig& c) { c.blocks_y = 100; }},
      {"block_min_m", [](MapgenConfig& c) { c.block_min_m = -1.0; }},
      {"block_max_m", [](MapgenConfig& c) { c.block_max_m = c.block_min_m / 2.0; }},
      {"corridor_min_m", [](MapgenConfig& c) { c.corridor_min_m = 0.5; }},
      {"corridor_max_m", [](MapgenConfig& c) { c.corridor_max_m = 0.7; }},
      {"blocks_x", [](MapgenConfig& c) { c.blocks_x = 64; c.block_max_m = 20.0; }},
      {"loop_probability", [](MapgenConfig& c) { c.loop_probability = 1.5; }},
      {"room_probability", [](MapgenConfig& c) { c.room_probability = -0.1; }},
      {"second_door_probability", [](MapgenConfig& c) { c.second_door_probability = 2.0; }},
      {"room_wall_max_m", [](MapgenConfig& c) { c.room_wall_max_m = 0.05; }},
      {"door_min_m", [](MapgenConfig& c) { c.door_min_m = 0.6; }},
      {"spurs", [](MapgenConfig& c) { c.spurs = -1; }},
      {"spur_width_min_m", [](MapgenConfig& c) { c.spur_width_min_m = 0.7; }},
      {"spur_depth_max_m", [](MapgenConfig& c) { c.spur_depth_max_m = 0.1; }},
      {"spur_margin_m", [](MapgenConfig& c) { c.spur_margin_m = 0.0; }},
      {"pillars", [](MapgenConfig& c) { c.pillars = -2; }},
      {"pillar_min_m", [](MapgenConfig& c) { c.pillar_min_m = 0.0; }},
      {"stubs", [](MapgenConfig& c) { c.stubs = -1; }},
      {"stub_thickness_m", [](MapgenConfig& c) { c.stub_thickness_m = 0.01; }},
      {"stub_max_m", [](MapgenConfig& c) { c.stub_max_m = 0.2; }},
      {"placement_tries", [](MapgenConfig& c) { c.placement_tries = 0; }},
      {"max_attempts", [](MapgenConfig& c) { c.max_attempts = 0; }},
  };
  for (const BadField& b : cases) {
    MapgenConfig cfg = default_mapgen_config();
    b.spoil(cfg);
    const std::string what = validation_error(cfg);
    EXPECT_EQ(what.rfind(std::string("mapgen.") + b.field + ":", 0), 0u) << b.field << ": " << what;
  }
}

TEST(mapgen_config, GenerateRejectsABadConfig) {
  MapgenConfig cfg = default_mapgen_config();
  cfg.corridor_min_m = 0.4;
  EXPECT_THROW(generate_map(cfg, 1), std::invalid_argument);
}

}  // namespace
}  // namespace situated::mapgen
