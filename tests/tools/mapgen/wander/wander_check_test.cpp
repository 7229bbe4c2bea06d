// The wander check: the body chain on generated maps, with the counts it reports.
#include <gtest/gtest.h>

#include <functional>
#include <utility>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "situated/geometry/world.hpp"
#include "situated/mapgen/mapgen.hpp"
#include "situated/mapgen/wander_check.hpp"

namespace situated::mapgen {
namespace {

std::string validation_error(const WanderCheckConfig& cfg) {
  try {
    validate(cfg);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(mapgen_wander, ValidateNamesTheField) {
  EXPECT_EQ(validation_error(default_wander_check_config()), "");
  WanderCheckConfig c = default_wander_check_config();
  c.events = 0;
  EXPECT_EQ(validation_error(c).rfind("wander_check.events:", 0), 0u) << validation_error(c);
  c = default_wander_check_config();
  c.max_scans = 0;
  EXPECT_EQ(validation_error(c).rfind("wander_check.max_scans:", 0), 0u) << validation_error(c);
  c = default_wander_check_config();
  c.start_clearance_m = -1.0;
  EXPECT_EQ(validation_error(c).rfind("wander_check.start_clearance_m:", 0), 0u) << validation_error(c);
  c = default_wander_check_config();
  c.chain.sim.robot.radius = 0.0;
  EXPECT_NE(validation_error(c).find("robot.radius"), std::string::npos) << validation_error(c);
  EXPECT_THROW(wander_check(default_mapgen_config(), 1, 0, default_wander_check_config()), std::invalid_argument);
}

TEST(mapgen_wander, SameSeedSameRun) {
  const GeneratedMap m = generate_map(default_mapgen_config(), 2);
  const geometry::World world = geometry::World::from_grid(m.grid);
  WanderCheckConfig c = default_wander_check_config();
  c.events = 15;
  const MapWander a = wander_world(world, c, 2), b = wander_world(world, c, 2);
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_DOUBLE_EQ(a.path_m, b.path_m);
  EXPECT_TRUE(world.is_free(a.start.position(), c.start_clearance_m));
  EXPECT_GT(a.path_m, 0.0);
}

// A solid grid of 0.05 m cells with the box [x0, x1) x [y0, y1) free.
geometry::World world_with_free_box(int w, int h, int x0, int y0, int x1, int y1) {
  geometry::OccupancyGrid g = geometry::make_grid(w, h, 0.05, geometry::kCellOccupied);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) g.at(x, y) = geometry::kCellFree;
  return geometry::World::from_grid(std::move(g));
}

TEST(mapgen_wander, ARunWithoutEventsIsStuck) {
  // A square ring corridor 1 m wide: no junction, no dead end, so no event in 2000 scans.
  geometry::OccupancyGrid g = geometry::make_grid(240, 240, 0.05, geometry::kCellOccupied);
  for (int y = 2; y < 238; ++y)
    for (int x = 2; x < 238; ++x)
      if (x < 22 || x >= 218 || y < 22 || y >= 218) g.at(x, y) = geometry::kCellFree;
  const geometry::World world = geometry::World::from_grid(std::move(g));
  const MapWander w = wander_world(world, default_wander_check_config(), 1);
  EXPECT_TRUE(w.stuck);
  EXPECT_EQ(w.events, 0);
  EXPECT_EQ(w.scans, 2000u);
  EXPECT_GT(w.path_m, 40.0) << "it drove round the ring";
  EXPECT_FALSE(w.clean());
}

TEST(mapgen_wander, CollisionsAreCounted) {
  // A 0.8 m corridor and a robot of radius 0.5 m: every move along it touches a wall.
  const geometry::World world = world_with_free_box(200, 40, 2, 10, 198, 26);
  WanderCheckConfig c = default_wander_check_config();
  c.chain.sim.robot.radius = 0.5;
  const MapWander w = wander_world(world, c, 1);
  EXPECT_GT(w.collisions, 0u);
  EXPECT_FALSE(w.clean());
}

TEST(mapgen_wander, ReportTotals) {
  WanderCheckReport r;
  r.maps.resize(3);
  r.maps[0].events = 10;
  r.maps[1].events = 4;
  r.maps[1].stuck = true;
  r.maps[2].events = 10;
  r.maps[2].collisions = 2;
  EXPECT_EQ(r.events(), 24);
  EXPECT_EQ(r.stuck_maps(), 1);
  EXPECT_EQ(r.collisions(), 2u);
  EXPECT_EQ(r.maps_with_collisions(), 1);
  EXPECT_FALSE(r.clean());
  r.maps.resize(1);
  EXPECT_TRUE(r.clean());
}

// The check over generated maps of every size: each map is wandered for all its events with no
// stuck run and no collision (true of the body as it is; see tools/mapgen/README.md for the
// full-size numbers).
TEST(mapgen_wander, GeneratedMapsWanderCleanly) {
  struct Batch {
    MapSize size;
    int maps;
  };
  WanderCheckConfig c = default_wander_check_config();
  c.events = 100;
  for (const Batch& b : {Batch{MapSize::kSmall, 8}, Batch{MapSize::kMedium, 4}, Batch{MapSize::kLarge, 3}}) {
    const WanderCheckReport r = wander_check(mapgen_config(b.size), 1, b.maps, c);
    ASSERT_EQ(r.maps.size(), static_cast<size_t>(b.maps));
    std::cout << to_string(b.size) << ": " << r.maps.size() << " maps, " << r.events() << " events, " << r.collisions()
              << " collisions, " << r.stuck_maps() << " stuck\n";
    for (const MapWander& m : r.maps) {
      EXPECT_EQ(m.events, c.events) << to_string(b.size) << " seed " << m.seed << " stuck after " << m.events << " events";
      EXPECT_EQ(m.collisions, 0u) << to_string(b.size) << " seed " << m.seed;
      EXPECT_GT(m.path_m, 20.0) << to_string(b.size) << " seed " << m.seed;
    }
    EXPECT_TRUE(r.clean());
  }
}

}  // namespace
}  // namespace situated::mapgen
