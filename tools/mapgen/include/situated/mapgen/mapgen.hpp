#pragma once
// Seeded random workspaces for tests: a lattice of blocks with streets between them (corridors
// with L corners, T junctions, crossings and dead ends), some blocks made rooms with doors,
// dead-end spurs, pillars and thin wall stubs, as an occupancy grid (0 free, 100 occupied).
// Same seed and config, same grid, cell for cell. Geometry and the standard library only.
#include <cstdint>
#include <string>

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/geometry/types.hpp"

namespace situated::mapgen {

// The size knob: small ~ the paper's room (2 x 1 blocks, ~8 x 5 m, corridors 0.8-1.4 m, 10-20
// branch points), medium 3 x 3 blocks of 1.5-3.5 m (~13 m across), large 3 x 3 city blocks of
// 4-7 m (~22 m across); medium and large have corridors 0.8-2 m wide.
enum class MapSize { kSmall, kMedium, kLarge };
// "small", "medium", "large"; throws std::invalid_argument naming `size` otherwise.
MapSize parse_map_size(const std::string& name);
std::string to_string(MapSize size);

struct MapgenConfig {
  double resolution_m = 0.05;        // m/cell of the grid
  double border_m = 0.2;             // m, solid margin outside the outermost streets
  double min_width_m = 0.8;          // m, least free width anywhere (a 0.36 m robot passes with 0.22 m to spare)
  int blocks_x = 2;                  // blocks along x (streets: blocks_x + 1)
  int blocks_y = 1;                  // blocks along y
  double block_min_m = 1.5;          // m, side of a block, drawn per row and column
  double block_max_m = 3.0;          // m
  double corridor_min_m = 0.8;       // m, width of a street, drawn per street line
  double corridor_max_m = 1.4;       // m
  double loop_probability = 0.5;     // chance that a street segment off the random spanning tree is kept
  double room_probability = 0.25;    // chance that a block is a room (when it borders a street)
  double room_wall_min_m = 0.1;      // m, wall thickness between a room and the street
  double room_wall_max_m = 0.3;      // m
  double door_min_m = 0.8;           // m, width of a door
  double door_max_m = 1.2;           // m
  double second_door_probability = 0.5;  // chance that a room gets a second door (on another side)
  int spurs = 2;                     // dead-end corridors tried off the streets
  double spur_width_min_m = 0.8;     // m
  double spur_width_max_m = 1.2;     // m
  double spur_depth_min_m = 0.8;     // m, how far a spur reaches into a block
  double spur_depth_max_m = 2.0;     // m
  double spur_margin_m = 0.1;        // m, solid kept between a spur and any other free space
  int pillars = 1;                   // pillars tried (square or round), min_width_m clear all round
  double pillar_min_m = 0.2;         // m, side or diameter
  double pillar_max_m = 0.4;         // m
  int stubs = 2;                     // thin wall stubs tried, standing out of a straight wall
  double stub_thickness_m = 0.1;     // m
  double stub_min_m = 0.3;           // m, length out of the wall
  double stub_max_m = 0.8;           // m
  int placement_tries = 40;          // random tries per spur, pillar or stub before it is left out
  int max_attempts = 20;             // whole maps drawn before giving up when a check fails
};
// The small size.
MapgenConfig default_mapgen_config();
MapgenConfig mapgen_config(MapSize size);
// Throws std::invalid_argument "mapgen.<field>: ..." naming the offending field.
void validate(const MapgenConfig& cfg);

// What a map holds (street nodes by degree; spurs, rooms, pillars and stubs placed).
struct MapStats {
  int crossings = 0;     // street nodes of degree 4
  int t_junctions = 0;   // degree 3
  int l_corners = 0;     // degree 2, turning
  int straights = 0;     // degree 2, straight on
  int street_ends = 0;   // degree 1: dead ends of the street network
  int spurs = 0;         // dead-end corridors into blocks
  int rooms = 0;
  int doors = 0;
  int pillars = 0;
  int stubs = 0;
  int dead_ends() const { return street_ends + spurs; }
};

struct GeneratedMap {
  geometry::OccupancyGrid grid;   // 0 free, 100 occupied; origin (0, 0, 0)
  geometry::Pose2 start;          // m, m, rad: middle of a street segment, heading along it
  MapStats stats;
  uint64_t seed = 0;
  int attempts = 1;               // maps drawn until one passed the checks
};

// The map of a seed. Throws std::invalid_argument for a bad config and std::runtime_error when
// max_attempts maps in a row fail the free-space check (free_space.hpp).
GeneratedMap generate_map(const MapgenConfig& cfg, uint64_t seed);

}  // namespace situated::mapgen
