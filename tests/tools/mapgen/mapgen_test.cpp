// The generator: determinism, connected free space, the least corridor width (by the distance
// transform), the features it promises, the start pose and the size knob.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "mapgen_test_support.hpp"
#include "situated/geometry/distance_transform.hpp"
#include "situated/geometry/grid_world.hpp"
#include "situated/geometry/world.hpp"
#include "situated/mapgen/free_space.hpp"
#include "situated/mapgen/map_files.hpp"
#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen {
namespace {

struct Sample {
  MapSize size;
  int seeds;  // seeds 1..seeds
};
// Enough maps to meet every feature, few enough for an ASan build.
const std::vector<Sample> kSamples = {{MapSize::kSmall, 20}, {MapSize::kMedium, 8}, {MapSize::kLarge, 3}};

TEST(mapgen, SameSeedSameBytes) {
  for (MapSize size : {MapSize::kSmall, MapSize::kLarge}) {
    const MapgenConfig cfg = mapgen_config(size);
    const GeneratedMap a = generate_map(cfg, 7), b = generate_map(cfg, 7);
    EXPECT_EQ(a.grid.width, b.grid.width);
    EXPECT_EQ(a.grid.height, b.grid.height);
    EXPECT_EQ(a.grid.data, b.grid.data) << to_string(size);
    EXPECT_EQ(pgm_bytes(a.grid), pgm_bytes(b.grid));
    EXPECT_EQ(map_yaml(a, "x.pgm"), map_yaml(b, "x.pgm"));
    EXPECT_EQ(a.stats.rooms, b.stats.rooms);
  }
}

TEST(mapgen, DifferentSeedsDiffer) {
  const MapgenConfig cfg = default_mapgen_config();
  std::vector<std::string> images;
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u, 1000u}) images.push_back(pgm_bytes(generate_map(cfg, seed).grid));
  for (size_t a = 0; a < images.size(); ++a)
    for (size_t b = a + 1; b < images.size(); ++b) EXPECT_NE(images[a], images[b]) << a << " vs " << b;
}

TEST(mapgen, FreeSpaceIsOneRegion) {
  for (const Sample& s : kSamples)
    for (int seed = 1; seed <= s.seeds; ++seed) {
      const GeneratedMap m = generate_map(mapgen_config(s.size), static_cast<uint64_t>(seed));
      const test::Regions free = test::regions_of(m.grid, [&](int x, int y) { return test::is_free(m.grid, x, y); });
      ASSERT_EQ(free.sizes.size(), 1u) << to_string(s.size) << " seed " << seed;
      EXPECT_FALSE(free.touches_edge[0]) << "the border is solid";
      // Every cell is either free or occupied.
      EXPECT_TRUE(std::all_of(m.grid.data.begin(), m.grid.data.end(),
                              [](std::int8_t v) { return v == geometry::kCellFree || v == geometry::kCellOccupied; }));
    }
}

// Where a disc of 0.8 m fits (centre 0.4 m from every solid cell centre, by GridWorld's distance
// transform), those places are one region, every free cell is within 0.4 m * sqrt(2) of one (the
// corner of a square room is), and the robot's disc (0.18 m) can move between all of them.
void expect_wide_everywhere(const GeneratedMap& m, const std::string& what) {
  const geometry::GridWorld world(m.grid);
  const double half = 0.4;
  auto wide = [&](int x, int y) { return test::is_free(m.grid, x, y) && world.centre_distance(x, y) >= half - 1e-9; };
  EXPECT_EQ(test::regions_of(m.grid, wide).sizes.size(), 1u) << what;
  std::vector<std::uint8_t> sites(m.grid.data.size());
  for (int y = 0; y < m.grid.height; ++y)
    for (int x = 0; x < m.grid.width; ++x) sites[m.grid.index(x, y)] = wide(x, y) ? 1 : 0;
  const std::vector<double> to_wide = geometry::squared_distance_transform(sites, m.grid.width, m.grid.height);
  const double reach_cells = half * std::numbers::sqrt2 / m.grid.resolution;
  double worst = 0.0;
  for (int y = 0; y < m.grid.height; ++y)
    for (int x = 0; x < m.grid.width; ++x)
      if (test::is_free(m.grid, x, y)) worst = std::max(worst, to_wide[m.grid.index(x, y)]);
  EXPECT_LE(std::sqrt(worst), reach_cells + 1e-9) << what << ": a free cell far from any 0.8 m gap";
  const double robot = 0.18 + m.grid.resolution;
  auto robot_fits = [&](int x, int y) { return test::is_free(m.grid, x, y) && world.centre_distance(x, y) >= robot; };
  EXPECT_EQ(test::regions_of(m.grid, robot_fits).sizes.size(), 1u) << what << ": the robot's free space is split";
}

TEST(mapgen, EveryGapIsAtLeast08Metres) {
  for (const Sample& s : kSamples)
    for (int seed = 1; seed <= s.seeds; ++seed) {
      const GeneratedMap m = generate_map(mapgen_config(s.size), static_cast<uint64_t>(seed));
      expect_wide_everywhere(m, to_string(s.size) + " seed " + std::to_string(seed));
      EXPECT_TRUE(check_free_space(m.grid, 0.8).ok());
    }
}

void add(MapStats& sum, const MapStats& s) {
  sum.crossings += s.crossings;
  sum.t_junctions += s.t_junctions;
  sum.l_corners += s.l_corners;
  sum.street_ends += s.street_ends;
  sum.spurs += s.spurs;
  sum.rooms += s.rooms;
  sum.pillars += s.pillars;
  sum.stubs += s.stubs;
}

TEST(mapgen, ProducesEveryFeature) {
  MapStats sum;
  int small_solids = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const GeneratedMap m = generate_map(mapgen_config(MapSize::kMedium), static_cast<uint64_t>(seed));
    const MapStats& s = m.stats;
    add(sum, s);
    EXPECT_GE(s.doors, s.rooms);
    // Pillars stand free: solid regions no larger than a 0.4 m square, away from the edge.
    const test::Regions solid = test::regions_of(m.grid, [&](int x, int y) { return !test::is_free(m.grid, x, y); });
    int small = 0;
    for (size_t k = 0; k < solid.sizes.size(); ++k) small += !solid.touches_edge[k] && solid.sizes[k] <= 8 * 8 ? 1 : 0;
    EXPECT_GE(small, s.pillars) << "seed " << seed;
    small_solids += small;
  }
  EXPECT_GT(sum.crossings, 0);
  EXPECT_GT(sum.t_junctions, 0);
  EXPECT_GT(sum.l_corners, 0);
  EXPECT_GT(sum.street_ends, 0);
  EXPECT_GT(sum.spurs, 0);
  EXPECT_GT(sum.rooms, 0);
  EXPECT_GT(sum.pillars, 0);
  EXPECT_GT(sum.stubs, 0);
  EXPECT_GT(small_solids, 0);
}

TEST(mapgen, StartPoseIsInACorridorHeadingAlongIt) {
  for (int seed = 1; seed <= 10; ++seed) {
    const GeneratedMap m = generate_map(default_mapgen_config(), static_cast<uint64_t>(seed));
    const geometry::World world = geometry::World::from_grid(m.grid);
    EXPECT_GE(world.clearance(m.start.position(), 1.0), 0.35) << "seed " << seed;
    const double quarter = m.start.theta / (0.5 * std::numbers::pi);
    EXPECT_NEAR(quarter, std::round(quarter), 1e-12);
  }
}

// The map's extent lies between the least and the most the config allows.
void expect_extent(const MapgenConfig& c, double extent_m, int blocks) {
  const double least = 2.0 * c.border_m + (blocks + 1) * c.corridor_min_m + blocks * c.block_min_m;
  const double most = 2.0 * c.border_m + (blocks + 1) * c.corridor_max_m + blocks * c.block_max_m;
  EXPECT_GE(extent_m, least - 1e-9);
  EXPECT_LE(extent_m, most + 1e-9);
}

TEST(mapgen, SizeKnob) {
  double widest_small = 0.0, narrowest_large = 1e9;
  for (int seed = 1; seed <= 5; ++seed)
    for (MapSize size : {MapSize::kSmall, MapSize::kMedium, MapSize::kLarge}) {
      const MapgenConfig c = mapgen_config(size);
      const GeneratedMap m = generate_map(c, static_cast<uint64_t>(seed));
      const double w = m.grid.width * m.grid.resolution, h = m.grid.height * m.grid.resolution;
      expect_extent(c, w, c.blocks_x);
      expect_extent(c, h, c.blocks_y);
      EXPECT_EQ(m.grid.resolution, 0.05);
      if (size == MapSize::kSmall) widest_small = std::max({widest_small, w, h});
      if (size == MapSize::kLarge) narrowest_large = std::min({narrowest_large, w, h});
    }
  EXPECT_LT(widest_small, 12.0);
  EXPECT_GT(narrowest_large, 15.0);
}

}  // namespace
}  // namespace situated::mapgen
