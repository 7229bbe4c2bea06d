#include "situated/mapgen/wander_check.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "situated/geometry/free_pose.hpp"

namespace situated::mapgen {
namespace {

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("wander_check.") + field + ": " + why);
}

}  // namespace

WanderCheckConfig default_wander_check_config() { return WanderCheckConfig{}; }

void validate(const WanderCheckConfig& c) {
  require(c.events >= 1, "events", "must be >= 1, got " + std::to_string(c.events));
  require(c.max_scans >= 1, "max_scans", "must be >= 1, got " + std::to_string(c.max_scans));
  require(std::isfinite(c.start_clearance_m) && c.start_clearance_m > 0.0, "start_clearance_m", "must be > 0 m");
  world_simulator::validate(c.chain.sim);
  sensor_driver::validate(c.chain.profile);
  branch_detector::validate(c.chain.detector);
}

MapWander wander_world(const geometry::World& world, const WanderCheckConfig& cfg, uint64_t seed) {
  MapWander w;
  w.seed = seed;
  w.width_m = world.bounds().width();
  w.height_m = world.bounds().height();
  geometry::FreePoseConfig fc = geometry::free_pose_config_defaults();
  fc.clearance_m = cfg.start_clearance_m;
  fc.seed = seed;
  w.start = geometry::pick_free_pose(world, fc);
  graph::Chain chain(world, cfg.chain, graph::initial_chain_state(cfg.chain, w.start, seed));
  while (w.events < cfg.events) {
    if (!chain.run_to_event(cfg.max_scans)) {
      w.stuck = true;
      break;
    }
    ++w.events;
  }
  w.collisions = chain.state().sim.collisions;
  w.scans = chain.scans();
  w.path_m = chain.state().sim.path;
  return w;
}

int WanderCheckReport::events() const {
  int n = 0;
  for (const MapWander& m : maps) n += m.events;
  return n;
}

uint64_t WanderCheckReport::collisions() const {
  uint64_t n = 0;
  for (const MapWander& m : maps) n += m.collisions;
  return n;
}

int WanderCheckReport::stuck_maps() const {
  int n = 0;
  for (const MapWander& m : maps) n += m.stuck ? 1 : 0;
  return n;
}

int WanderCheckReport::maps_with_collisions() const {
  int n = 0;
  for (const MapWander& m : maps) n += m.collisions > 0 ? 1 : 0;
  return n;
}

WanderCheckReport wander_check(const MapgenConfig& map_cfg, uint64_t first_seed, int maps, const WanderCheckConfig& cfg,
                               const std::function<void(const MapWander&)>& on_map) {
  validate(map_cfg);
  validate(cfg);
  if (maps < 1) throw std::invalid_argument("wander_check.maps: must be >= 1, got " + std::to_string(maps));
  WanderCheckReport report;
  for (int k = 0; k < maps; ++k) {
    const uint64_t seed = first_seed + static_cast<uint64_t>(k);
    const geometry::World world = geometry::World::from_grid(generate_map(map_cfg, seed).grid);
    report.maps.push_back(wander_world(world, cfg, seed));
    if (on_map) on_map(report.maps.back());
  }
  return report;
}

}  // namespace situated::mapgen
