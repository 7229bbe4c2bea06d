#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen {
namespace {

// The largest grid side accepted, cells (a 0.05 m grid 800 m across).
constexpr double kMaxCellsPerAxis = 16384.0;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("mapgen.") + field + ": " + why);
}

void require_range(double lo, double hi, const char* lo_field, const char* hi_field) {
  require(std::isfinite(lo) && lo > 0.0, lo_field, "must be > 0 m, got " + fmt(lo));
  require(std::isfinite(hi) && hi >= lo, hi_field, "must be >= " + std::string(lo_field) + " (" + fmt(lo) + " m), got " + fmt(hi));
}

void require_probability(double p, const char* field) {
  require(p >= 0.0 && p <= 1.0, field, "must be in [0, 1], got " + fmt(p));
}

void require_count(int n, const char* field) { require(n >= 0, field, "must be >= 0, got " + std::to_string(n)); }

// The widest the map can get along one axis, cells.
void require_fits(int blocks, const MapgenConfig& c, const char* field) {
  const double most = (2.0 * c.border_m + (blocks + 1) * c.corridor_max_m + blocks * c.block_max_m) / c.resolution_m;
  require(most <= kMaxCellsPerAxis, field,
          "the map could reach " + fmt(std::ceil(most)) + " cells along this axis (at most " + fmt(kMaxCellsPerAxis) + ")");
}

void validate_sizes(const MapgenConfig& c) {
  require(std::isfinite(c.resolution_m) && c.resolution_m > 0.0 && c.resolution_m <= 0.2, "resolution_m",
          "must be in (0, 0.2] m/cell, got " + fmt(c.resolution_m));
  require(std::isfinite(c.min_width_m) && c.min_width_m >= 4.0 * c.resolution_m, "min_width_m",
          "must be >= 4 cells (" + fmt(4.0 * c.resolution_m) + " m), got " + fmt(c.min_width_m));
  require(std::isfinite(c.border_m) && c.border_m >= c.resolution_m, "border_m",
          "must be >= one cell (" + fmt(c.resolution_m) + " m), got " + fmt(c.border_m));
  require(c.blocks_x >= 1 && c.blocks_x <= 64, "blocks_x", "must be in 1..64, got " + std::to_string(c.blocks_x));
  require(c.blocks_y >= 1 && c.blocks_y <= 64, "blocks_y", "must be in 1..64, got " + std::to_string(c.blocks_y));
  require_range(c.block_min_m, c.block_max_m, "block_min_m", "block_max_m");
  require_range(c.corridor_min_m, c.corridor_max_m, "corridor_min_m", "corridor_max_m");
  require(c.corridor_min_m >= c.min_width_m, "corridor_min_m",
          "must be >= min_width_m (" + fmt(c.min_width_m) + " m), got " + fmt(c.corridor_min_m));
  require_fits(c.blocks_x, c, "blocks_x");
  require_fits(c.blocks_y, c, "blocks_y");
}

void validate_features(const MapgenConfig& c) {
  require_probability(c.loop_probability, "loop_probability");
  require_probability(c.room_probability, "room_probability");
  require_probability(c.second_door_probability, "second_door_probability");
  require_range(c.room_wall_min_m, c.room_wall_max_m, "room_wall_min_m", "room_wall_max_m");
  require_range(c.door_min_m, c.door_max_m, "door_min_m", "door_max_m");
  require(c.door_min_m >= c.min_width_m, "door_min_m", "must be >= min_width_m (" + fmt(c.min_width_m) + " m), got " + fmt(c.door_min_m));
  require_count(c.spurs, "spurs");
  require_range(c.spur_width_min_m, c.spur_width_max_m, "spur_width_min_m", "spur_width_max_m");
  require(c.spur_width_min_m >= c.min_width_m, "spur_width_min_m",
          "must be >= min_width_m (" + fmt(c.min_width_m) + " m), got " + fmt(c.spur_width_min_m));
  require_range(c.spur_depth_min_m, c.spur_depth_max_m, "spur_depth_min_m", "spur_depth_max_m");
  require(std::isfinite(c.spur_margin_m) && c.spur_margin_m >= c.resolution_m, "spur_margin_m",
          "must be >= one cell (" + fmt(c.resolution_m) + " m), got " + fmt(c.spur_margin_m));
  require_count(c.pillars, "pillars");
  require_range(c.pillar_min_m, c.pillar_max_m, "pillar_min_m", "pillar_max_m");
  require_count(c.stubs, "stubs");
  require(std::isfinite(c.stub_thickness_m) && c.stub_thickness_m >= c.resolution_m, "stub_thickness_m",
          "must be >= one cell (" + fmt(c.resolution_m) + " m), got " + fmt(c.stub_thickness_m));
  require_range(c.stub_min_m, c.stub_max_m, "stub_min_m", "stub_max_m");
  require(c.placement_tries >= 1, "placement_tries", "must be >= 1, got " + std::to_string(c.placement_tries));
  require(c.max_attempts >= 1, "max_attempts", "must be >= 1, got " + std::to_string(c.max_attempts));
}

}  // namespace

MapSize parse_map_size(const std::string& name) {
  if (name == "small") return MapSize::kSmall;
  if (name == "medium") return MapSize::kMedium;
  if (name == "large") return MapSize::kLarge;
  throw std::invalid_argument("size: expected small, medium or large, got '" + name + "'");
}

std::string to_string(MapSize size) {
  switch (size) {
    case MapSize::kSmall: return "small";
    case MapSize::kMedium: return "medium";
    case MapSize::kLarge: return "large";
  }
  return "?";
}

MapgenConfig default_mapgen_config() { return MapgenConfig{}; }

MapgenConfig mapgen_config(MapSize size) {
  MapgenConfig c = default_mapgen_config();
  if (size == MapSize::kSmall) return c;
  c.blocks_x = c.blocks_y = 3;
  c.corridor_max_m = 2.0;
  if (size == MapSize::kMedium) {
    c.block_max_m = 3.5;
    c.room_probability = 0.3;
    c.spurs = 4;
    c.pillars = 3;
    c.stubs = 4;
    return c;
  }
  c.block_min_m = 4.0;
  c.block_max_m = 7.0;
  c.room_probability = 0.5;
  c.spurs = 8;
  c.pillars = 8;
  c.stubs = 8;
  return c;
}

void validate(const MapgenConfig& c) {
  validate_sizes(c);
  validate_features(c);
}

}  // namespace situated::mapgen
