#pragma once
// Probing the noise-free simulator for the ground-truth graph (graph.hpp).
//
// The chain of the three body services runs in-process, with no DDS, exactly as the messages
// carry it (float angles, nanosecond stamps, yaw through a quaternion): simulator scan ->
// range profile -> branch detector -> command -> simulator step. The probe
//  1. wanders from several start poses (the workspace's own and seeded free poses) under
//     random decisions, recording at every event the true pose and the full chain state just
//     before the scan that produced it (SimState and Detector are copyable);
//  2. clusters the events (after a warm-up per start) into nodes by kind, position (leader
//     clustering, then reassignment to the nearest centre until stable) and arrival heading (a
//     place's headings are cut at every gap of at least heading_gap: the modes of arrival; a
//     run of fewer than min_mode_events rejoins its nearer neighbour);
//  3. forces every (node, decision) from saved states of different visits of the node
//     (set_plan({decision}) on a copy of the state) until each has trials_per_decision trials,
//     adding the nodes those trials reach;
//  4. keeps, per (node, decision), the majority next node, with the agreement of the trials.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "situated/branch_detector/detector.hpp"
#include "situated/geometry/types.hpp"
#include "situated/geometry/world.hpp"
#include "situated/graph/graph.hpp"
#include "situated/sensor_driver/range_profile.hpp"
#include "situated/world_simulator/sim.hpp"

namespace situated::graph {

// The parameters of the three services (their defaults, as the services start with).
struct ChainConfig {
  world_simulator::SimConfig sim = world_simulator::default_sim_config();
  sensor_driver::ProfileConfig profile = sensor_driver::default_profile_config();
  branch_detector::DetectorConfig detector = branch_detector::default_detector_config();
};
ChainConfig default_chain_config();

// Everything that evolves: copy it to save and restore the robot with its detector.
struct ChainState {
  world_simulator::SimState sim;
  branch_detector::Detector detector;
};
// The state of a robot placed at `start`, the detector's random policy seeded with detector_seed.
ChainState initial_chain_state(const ChainConfig& cfg, const geometry::Pose2& start, uint64_t detector_seed);

struct ChainEvent {
  branch_detector::Event event;
  Pose pose;                     // true pose at the scan that produced the event
  double path = 0.0;             // m, true path length of the robot since its start, at the event
  std::optional<ChainState> before;  // the state just before that scan (when asked for)
};

// The three kernels chained in one process. The world must outlive the chain.
class Chain {
 public:
  Chain(const geometry::World& world, const ChainConfig& cfg, ChainState state);

  // One cycle: scan -> profile -> detector -> command -> one simulator step.
  std::optional<ChainEvent> cycle(bool keep_before = false);
  // Cycles until an event or max_scans cycles (none). With `trail`, appends the true positions
  // passed, every trail_spacing m of path.
  std::optional<ChainEvent> run_to_event(int max_scans, bool keep_before = false, std::vector<Point>* trail = nullptr,
                                         double trail_spacing = 0.1);

  ChainState& state() { return state_; }
  const ChainState& state() const { return state_; }
  uint64_t scans() const { return scans_; }

 private:
  const geometry::World& world_;
  ChainConfig cfg_;
  ChainState state_;
  uint64_t scans_ = 0;
  double trail_last_ = -1.0;
};

struct ProbeConfig {
  uint64_t seed = 1;                 // seeds the start poses and the random decisions
  int starts = 8;                    // start poses: the workspace's own (if any) + seeded free poses
  double start_clearance = 0.5;      // m, clearance of a seeded start pose (as world_simulator's)
  int wander_events = 300;           // events per start under random decisions
  int warmup_events = 3;             // first events of each start left out (the transient)
  int trials_per_decision = 6;       // forced trials per (node, decision), at least
  int max_rounds = 12;               // rounds of forcing and re-clustering before giving up
  int max_scans_per_event = 2000;    // scans without an event after which a trial counts as stuck
  LocateConfig cluster;              // m and rad: position gate 0.4 m, largest heading deviation 45 degrees
  double heading_gap = 0.1745;       // rad (10 degrees): a gap this wide in a place's arrival headings splits it
  int min_mode_events = 3;           // a split-off run of fewer events is an outlier: it rejoins its nearer neighbour
  ChainConfig chain;                 // noise and slip are forced to 0
};
ProbeConfig default_probe_config();
void validate(const ProbeConfig& cfg);  // throws std::invalid_argument naming the field

struct ProbeStats {
  uint64_t scans = 0;              // chain cycles simulated
  int wander_events = 0;           // events recorded while wandering (after warm-up)
  int forced_trials = 0;           // (node, decision) trials run from saved states
  int trials = 0;                  // all transitions counted (wandering + forced)
  int agreeing_trials = 0;         // of those, reaching the majority next node
  int place_agreeing_trials = 0;   // of those, reaching the majority next node's place (maybe another arrival mode)
  int pairs = 0;                   // (node, decision) pairs tried
  int uncertain_pairs = 0;         // of those, with trials reaching more than one next node
  double mean_pair_agreement = 1.0;  // agreement averaged over the pairs (each pair weighs the same)
  int stuck_trials = 0;            // trials with no event within max_scans_per_event
  int replay_mismatches = 0;       // restored states whose first event was not the saved one
  int mislocated_visits = 0;       // events that locate() puts in another node than the probe
  int rounds = 0;                  // forcing rounds used
  int collisions = 0;              // simulator collisions over all runs
  bool complete = false;           // every (node, decision) has an edge
  double min_separation = 0.0;     // m, least distance between two places' nodes of one kind whose headings differ <= cluster.heading
  double min_heading_separation = 0.0;  // rad, least heading difference between two nodes of one place (arrival modes)
  double max_spread = 0.0;         // m, largest distance of an event from its node
  double max_heading_spread = 0.0; // rad
  double wall_seconds = 0.0;
  double agreement() const { return trials > 0 ? static_cast<double>(agreeing_trials) / trials : 1.0; }
  double place_agreement() const { return trials > 0 ? static_cast<double>(place_agreeing_trials) / trials : 1.0; }
};

// One event the probe recorded, and the node it was put in.
struct ProbeEvent {
  Pose pose;
  NodeKind kind = NodeKind::Branch;
  int node = 0;
  int from_event = -1;   // the event whose (node, decision) trial led here; -1 for a first event
  int decision = 0;      // that trial's decision
  double focus = 0.0;    // rad, robot frame at that event: the focus its decision left (0 at a terminal's turn)
};

struct ProbeResult {
  Graph graph;
  ProbeStats stats;
  std::vector<ProbeEvent> events;  // every event recorded (wandering after warm-up, and trials)
  // A saved chain state per node: just before the scan of one of its events (restore it,
  // set_plan, run: the first event is at the node).
  std::vector<ChainState> node_states;
};

// Throws std::invalid_argument for a bad config, std::runtime_error when no start pose is free.
ProbeResult probe(const geometry::World& world, const std::string& workspace_name,
                  const std::optional<geometry::Pose2>& workspace_start, const ProbeConfig& cfg,
                  const std::function<void(const std::string&)>& progress = {});

// What Detector::set_plan takes to drive a route: its program when terminal points take a plan
// entry (cfg.plan_steps_terminals, the default), else its branch decisions only.
std::vector<uint8_t> detector_plan(const Route& route, const branch_detector::DetectorConfig& cfg);

// Runs the chain (noise off) from `state` with `plan` (as Detector::set_plan takes it) for
// `events` events; returns them (fewer when one takes more than max_scans). The detector keeps
// the config it was made with (it travels in the state); cfg.sim and cfg.profile are used.
std::vector<ChainEvent> execute(const geometry::World& world, const ChainConfig& cfg, const ChainState& state,
                                std::span<const uint8_t> plan, int events, int max_scans = 2000);

// Executes distance-shortest routes (at most tau_max steps) in the chain from the saved state of
// their start node, for `pairs` random ordered pairs (seeded; all pairs when pairs >= n(n-1)),
// and counts those whose last event locates to the goal.
struct RouteCheck {
  int tried = 0;
  int arrived = 0;            // the last event is at the goal node
  int arrived_place = 0;      // ... or at another arrival mode of the goal's place
  int followed = 0;           // every event on the way located to the route's node
  double fraction() const { return tried > 0 ? static_cast<double>(arrived) / tried : 1.0; }
};
RouteCheck check_routes(const geometry::World& world, const ProbeConfig& cfg, const ProbeResult& result, int tau_max,
                        int pairs, uint64_t seed);

nlohmann::json to_json(const ProbeConfig& cfg);
nlohmann::json to_json(const ProbeStats& stats);
// The graph.json of a probe: the graph, the workspace file it was probed on and the probe's
// configuration (what `situated goal --graph` and the analysis scripts read).
nlohmann::json graph_file_json(const Graph& g, const std::string& workspace_path, const ProbeConfig& cfg);

}  // namespace situated::graph
