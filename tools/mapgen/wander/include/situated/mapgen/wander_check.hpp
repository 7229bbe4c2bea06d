#pragma once
// The wander check: generated maps wandered by the robot's body in-process (graph::Chain:
// simulator scan -> range profile -> branch detector -> command -> simulator step, the services'
// parameters as they start), counting per map the events reached, whether a run reached no event
// within the scan budget (stuck) and the simulator's collisions.
#include <cstdint>
#include <functional>
#include <vector>

#include "situated/geometry/types.hpp"
#include "situated/geometry/world.hpp"
#include "situated/graph/probe.hpp"
#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen {

struct WanderCheckConfig {
  int events = 100;                  // events wandered per map
  int max_scans = 2000;              // scans (0.15 s each) without an event after which a run is stuck
  double start_clearance_m = 0.3;    // m, clearance of the start pose (robot radius 0.18 m + 0.12 m)
  graph::ChainConfig chain = graph::default_chain_config();  // the body, as its services start
};
// max_scans 2000 (300 s of simulated time): graph::ProbeConfig's max_scans_per_event.
WanderCheckConfig default_wander_check_config();
// Throws std::invalid_argument "wander_check.<field>: ..." naming the field.
void validate(const WanderCheckConfig& cfg);

struct MapWander {
  uint64_t seed = 0;          // the map's seed; it also seeds the start pose and the decisions
  double width_m = 0.0;       // m, the map's extent
  double height_m = 0.0;      // m
  geometry::Pose2 start;      // geometry::pick_free_pose, heading toward the most open direction
  int events = 0;             // events reached
  bool stuck = false;         // a run reached no event within max_scans; the wander stops there
  uint32_t collisions = 0;    // simulator collision onsets (motion blocked by a wall)
  uint64_t scans = 0;         // chain cycles
  double path_m = 0.0;        // m, true path length
  bool clean() const { return !stuck && collisions == 0; }
};

// Wanders one world for cfg.events events from a free start pose drawn with the seed.
MapWander wander_world(const geometry::World& world, const WanderCheckConfig& cfg, uint64_t seed);

struct WanderCheckReport {
  std::vector<MapWander> maps;
  int events() const;
  uint64_t collisions() const;
  int stuck_maps() const;
  int maps_with_collisions() const;
  bool clean() const { return stuck_maps() == 0 && collisions() == 0; }
};

// Maps of seeds first_seed, first_seed + 1, ... (maps of them) generated with map_cfg, each
// wandered; on_map sees each map's result as it is done.
WanderCheckReport wander_check(const MapgenConfig& map_cfg, uint64_t first_seed, int maps, const WanderCheckConfig& cfg,
                               const std::function<void(const MapWander&)>& on_map = {});

}  // namespace situated::mapgen
