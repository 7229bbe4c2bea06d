#include "map_commands.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>

#include "command.hpp"
#include "experiment_common.hpp"
#include "plots.hpp"
#include "situated/graph/graph.hpp"
#include "situated/graph/probe.hpp"
#include "situated/mapgen/map_files.hpp"
#include "situated/mapgen/mapgen.hpp"
#include "situated/mapgen/wander_check.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace {
namespace fs = std::filesystem;

struct MapShowOptions {
  std::string workspace;
  std::string json_path;
  double resolution = 0.05;  // m per cell for polygon workspaces
};

int run_map_show(const MapShowOptions& o) {
  const auto path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs());
  const workspace::Workspace ws = workspace::load_workspace(path.string());
  const nlohmann::json j = workspace::occupancy_json(ws, o.resolution);
  if (o.json_path.empty() || o.json_path == "-") {
    std::cout << j.dump() << "\n";
  } else {
    std::ofstream f(o.json_path);
    if (!f) throw std::runtime_error("cannot write " + o.json_path);
    f << j.dump() << "\n";
  }
  std::cerr << ws.name << ": " << j["width"] << " x " << j["height"] << " cells at " << j["resolution"] << " m, origin "
            << j["origin"].dump() << (ws.start ? ", has a start pose" : ", no start pose") << "\n";
  return 0;
}

struct MapGraphOptions {
  std::string workspace;
  std::string out = "graph.json";
  std::string plot;                 // PNG of the map with the graph; empty: none
  std::string events_path;          // every probed event as JSON; empty: none
  graph::ProbeConfig probe = graph::default_probe_config();
  double heading_deg = 45.0;        // deg, largest heading deviation of a node (probe.cluster.heading)
  double heading_gap_deg = 10.0;    // deg, a gap this wide in a place's headings splits it (probe.heading_gap)
  int tau_max = 15;                 // steps, paper: tau_max = 15
  bool routes = true;               // write the shortest routes of all pairs within tau_max
  int routes_max_nodes = 200;       // larger graphs get no all-pairs arrays (min_steps, routes) in graph.json
  int check_pairs = 200;            // random pairs whose shortest route is executed in the simulator
  bool quiet = false;
  std::vector<std::string> set;     // service.param=value of the body's services (the run it judges)
};

int run_map_graph(MapGraphOptions o) {
  const auto path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs());
  const workspace::Workspace ws = workspace::load_workspace(path.string());
  if (o.tau_max < 1) throw std::invalid_argument("--tau-max must be >= 1");
  if (!o.set.empty()) {
    // The robot of the run: its --set entries on the defaults (--tie-margin stays what it says).
    const double tie = o.probe.chain.profile.tie_margin;
    o.probe.chain = chain_config_from_sets(o.set);
    o.probe.chain.profile.tie_margin = tie;
  }
  o.probe.cluster.heading = o.heading_deg * std::numbers::pi / 180.0;
  o.probe.heading_gap = o.heading_gap_deg * std::numbers::pi / 180.0;
  graph::validate(o.probe);
  std::cerr << "map graph: " << ws.name << " (" << path.string() << "), seed " << o.probe.seed << ", " << o.probe.starts
            << " starts x " << o.probe.wander_events << " events, " << o.probe.trials_per_decision
            << " trials per decision, cluster " << o.probe.cluster.radius << " m / " << o.heading_deg << " deg, heading gap "
            << o.heading_gap_deg << " deg\n";
  const graph::ProbeResult r = graph::probe(ws.world, ws.name, ws.start, o.probe, [&](const std::string& s) {
    if (!o.quiet) std::cerr << "  " << s << "\n";
  });
  const graph::Graph& g = r.graph;
  int branches = 0;
  for (const graph::Node& n : g.nodes) branches += n.kind == graph::NodeKind::Branch ? 1 : 0;
  const graph::Reachability reach = graph::reachability(g, o.tau_max);

  nlohmann::json j = graph::graph_file_json(g, path.string(), o.probe);
  nlohmann::json stats = graph::to_json(r.stats);
  stats["nodes"] = g.size();
  stats["branch_nodes"] = branches;
  stats["terminal_nodes"] = g.size() - branches;
  stats["edges"] = g.edges.size();
  stats["tau_max"] = o.tau_max;
  stats["pairs_within_tau_max"] = reach.pairs_within;
  stats["pairs_total"] = g.size() * (g.size() - 1);
  int strongly = 0;  // ordered pairs reachable at all
  for (int a = 0; a < g.size(); ++a)
    for (int b = 0; b < g.size(); ++b)
      if (a != b && reach.min_steps[static_cast<size_t>(a)][static_cast<size_t>(b)] >= 0) ++strongly;
  stats["pairs_reachable"] = strongly;
  if (o.check_pairs > 0) {
    if (!o.quiet) std::cerr << "  executing the shortest routes of " << o.check_pairs << " random pairs\n";
    const graph::RouteCheck rc = graph::check_routes(ws.world, o.probe, r, o.tau_max, o.check_pairs, o.probe.seed);
    stats["route_check"] = {{"pairs", rc.tried},
                            {"arrived", rc.arrived},
                            {"arrived_fraction", rc.fraction()},
                            {"arrived_place", rc.arrived_place},
                            {"followed", rc.followed},
                            {"note", "distance-shortest route within tau_max executed from a saved state of its start "
                                     "node; arrived: the last event locates to the goal"}};
    std::cout << "route check: " << rc.arrived << "/" << rc.tried << " shortest routes arrived ("
              << rc.arrived_place << " at the goal's place, " << rc.followed << " followed event by event)\n";
  }
  j["stats"] = stats;
  j["route_metric"] =
      "distance: a route is the least total travel distance within tau_max steps (ties: fewer steps); "
      "steps = events passed; program = one decision per step (0 at terminals), what Detector::set_plan takes "
      "(terminal points take an entry); branch_plan = the branch decisions only (plan_steps_terminals off)";
  if (g.size() <= o.routes_max_nodes) {
    j["min_steps"] = reach.min_steps;
    if (o.routes) j["routes"] = graph::routes_json(g, o.tau_max);
  } else {
    std::cerr << "map graph: " << g.size() << " nodes > --routes-max-nodes " << o.routes_max_nodes
              << ": min_steps and routes left out of " << o.out << "\n";
  }
  {
    std::ofstream f(o.out);
    if (!f) throw std::runtime_error("cannot write " + o.out);
    f << j.dump(1) << "\n";
  }
  if (!o.events_path.empty()) {
    nlohmann::json ev = nlohmann::json::array();
    for (const graph::ProbeEvent& e : r.events)
      ev.push_back({{"x", e.pose.x}, {"y", e.pose.y}, {"yaw", e.pose.yaw}, {"kind", graph::to_string(e.kind)}, {"node", e.node},
                    {"from_event", e.from_event}, {"decision", e.decision}, {"focus", e.focus}});
    std::ofstream f(o.events_path);
    if (!f) throw std::runtime_error("cannot write " + o.events_path);
    f << ev.dump() << "\n";
  }
  if (!o.plot.empty()) {
    const fs::path data_path = fs::path(o.plot).replace_extension(".data.json");
    nlohmann::json data{{"map", workspace::occupancy_json(ws, 0.02)}};
    std::ofstream(data_path) << data.dump() << "\n";
    run_plot("graph_plot.py", {data_path.string(), o.out, o.plot});
  }
  std::cout << "graph " << ws.name << ": " << g.size() << " nodes (" << branches << " branch, " << g.size() - branches
            << " terminal), " << g.edges.size() << " edges, agreement " << r.stats.agreement() << " over "
            << r.stats.trials << " trials, " << reach.pairs_within << "/" << g.size() * (g.size() - 1)
            << " pairs within " << o.tau_max << " steps, " << r.stats.scans << " scans in " << r.stats.wall_seconds
            << " s\n";
  std::cout << "wrote " << o.out << (o.plot.empty() ? "" : " and " + o.plot) << "\n";
  if (!r.stats.complete) {
    std::cerr << "map graph: incomplete: some (node, decision) has no edge (stuck trials: " << r.stats.stuck_trials
              << "); raise --trials or --rounds\n";
    return kExitFailure;
  }
  return 0;
}

// ---- map generate / map wander-check ----

// The directory --out names, made if missing. Throws std::invalid_argument naming --out.
fs::path output_dir(const std::string& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw std::invalid_argument("--out: cannot make directory '" + out + "'" + (ec ? ": " + ec.message() : ": not a directory"));
  return out;
}

// The last of `count` seeds from `first`; throws std::invalid_argument naming count_option on overflow.
uint64_t last_seed(uint64_t first, int count, const char* count_option) {
  if (static_cast<uint64_t>(count - 1) > std::numeric_limits<uint64_t>::max() - first)
    throw std::invalid_argument(std::string(count_option) + ": seed + " + count_option + " - 1 exceeds 2^64 - 1");
  return first + static_cast<uint64_t>(count - 1);
}

// An RGB preview, one pixel per cell: free white, solid black, the robot at the start pose red.
void write_preview_png(const mapgen::GeneratedMap& map, const fs::path& path) {
  const geometry::OccupancyGrid& g = map.grid;
  std::vector<unsigned char> rgb(static_cast<size_t>(g.width) * static_cast<size_t>(g.height) * 3);
  const double robot_cells = 0.18 / g.resolution;
  const double sx = map.start.x / g.resolution, sy = map.start.y / g.resolution;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      unsigned char* px = &rgb[(static_cast<size_t>(g.height - 1 - y) * static_cast<size_t>(g.width) + static_cast<size_t>(x)) * 3];
      const unsigned char v = g.at(x, y) >= 0 && g.at(x, y) < 65 ? 255 : 0;
      // The robot's disc at the start, and its heading as the half of the disc in front.
      const double dx = x + 0.5 - sx, dy = y + 0.5 - sy;
      const bool robot = dx * dx + dy * dy <= robot_cells * robot_cells;
      const bool front = dx * std::cos(map.start.theta) + dy * std::sin(map.start.theta) > 0.0;
      px[0] = robot ? 220 : v;
      px[1] = robot ? (front ? 140 : 30) : v;
      px[2] = robot ? 30 : v;
    }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(g.width);
  image.height = static_cast<png_uint_32>(g.height);
  image.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&image, path.c_str(), 0, rgb.data(), 0, nullptr))
    throw std::runtime_error("cannot write " + path.string() + ": " + image.message);
}

std::string summary(const mapgen::GeneratedMap& m) {
  const mapgen::MapStats& s = m.stats;
  char b[256];
  std::snprintf(b, sizeof b, "%.1f x %.1f m; crossings %d, T junctions %d, L corners %d, dead ends %d (spurs %d), rooms %d, pillars %d, stubs %d",
                m.grid.width * m.grid.resolution, m.grid.height * m.grid.resolution, s.crossings, s.t_junctions, s.l_corners,
                s.dead_ends(), s.spurs, s.rooms, s.pillars, s.stubs);
  return b;
}

struct MapGenerateOptions {
  uint64_t seed = 1;
  std::string size = "small";
  int count = 1;
  std::string out;
  bool png = false;
};

int run_map_generate(const MapGenerateOptions& o) {
  const mapgen::MapgenConfig cfg = mapgen::mapgen_config(mapgen::parse_map_size(o.size));
  const uint64_t last = last_seed(o.seed, o.count, "--count");
  const fs::path dir = output_dir(o.out);
  for (uint64_t seed = o.seed;; ++seed) {
    const mapgen::GeneratedMap map = mapgen::generate_map(cfg, seed);
    const std::string stem = "gen-" + std::to_string(seed);
    const mapgen::MapFiles files = mapgen::write_map_files(map, dir, stem);
    if (o.png) write_preview_png(map, dir / (stem + ".png"));
    std::cout << files.yaml.string() << ": " << summary(map) << "\n";
    if (seed == last) break;
  }
  return 0;
}

struct MapWanderCheckOptions {
  int maps = 50;
  int events = 100;
  uint64_t seed = 1;
  std::string size = "small";
  int max_scans = mapgen::default_wander_check_config().max_scans;
  std::vector<std::string> set;  // service.param=value of the body's services
};

void print_map_wander(const mapgen::MapWander& m, int events) {
  char b[256];
  std::snprintf(b, sizeof b, "seed %llu (%.1f x %.1f m): events %d/%d, collisions %u, stuck %s (%llu scans, %.1f m)",
                static_cast<unsigned long long>(m.seed), m.width_m, m.height_m, m.events, events, m.collisions,
                m.stuck ? "yes" : "no", static_cast<unsigned long long>(m.scans), m.path_m);
  std::cout << b << std::endl;
}

int run_map_wander_check(const MapWanderCheckOptions& o) {
  const mapgen::MapgenConfig map_cfg = mapgen::mapgen_config(mapgen::parse_map_size(o.size));
  mapgen::WanderCheckConfig cfg = mapgen::default_wander_check_config();
  cfg.events = o.events;
  cfg.max_scans = o.max_scans;
  if (!o.set.empty()) cfg.chain = chain_config_from_sets(o.set);
  last_seed(o.seed, o.maps, "--maps");
  std::cout << "wander check: " << o.maps << " " << o.size << " maps from seed " << o.seed << ", " << o.events
            << " events each, stuck after " << o.max_scans << " scans without an event" << std::endl;
  const mapgen::WanderCheckReport r =
      mapgen::wander_check(map_cfg, o.seed, o.maps, cfg, [&](const mapgen::MapWander& m) { print_map_wander(m, o.events); });
  std::cout << "total: " << r.maps.size() << " maps, " << r.events() << " events, " << r.collisions() << " collisions on "
            << r.maps_with_collisions() << " maps, " << r.stuck_maps() << " maps stuck\n";
  if (r.clean()) return 0;
  std::cerr << "map wander-check: not clean; write a map to look at: situated map generate --size " << o.size
            << " --seed SEED --png --out DIR\n";
  return kExitFailure;
}

// A seed in decimal digits without leading zeros, at most 2^64 - 1: CLI11 would turn "-3" into
// 2^64 - 3, clamp 2^64 and read "010" as octal.
CLI::Validator seed_digits() {
  return CLI::Validator(
      [](std::string& s) {
        const std::string max = std::to_string(std::numeric_limits<uint64_t>::max());
        const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos && (s == "0" || s[0] != '0');
        const bool fits = digits && (s.size() < max.size() || (s.size() == max.size() && s <= max));
        return fits ? std::string() : "must be a whole number 0.." + max + " in decimal, got '" + s + "'";
      },
      "", "seed");
}

// A usage error (std::invalid_argument from the options) is printed and exits kExitUsage.
template <typename F>
int usage_errors_named(const char* command, F&& run) {
  try {
    return run();
  } catch (const std::invalid_argument& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace

void add_map_show_command(CLI::App& map) {
  auto o = std::make_shared<MapShowOptions>();  // owned by the action below, which the app keeps
  CLI::App* c = map.add_subcommand("show", "write a workspace as nav_msgs/OccupancyGrid JSON (width, height, resolution, origin, data)");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--json", o->json_path, "output file ('-' or none: stdout)");
  c->add_option("--resolution", o->resolution, "m per cell when rasterising a polygon workspace")->capture_default_str();
  set_action(*c, [o] { return run_map_show(*o); });

  add_map_graph_command(map);
  add_map_generate_command(map);
  add_map_wander_check_command(map);
}

void add_map_graph_command(CLI::App& map) {
  auto o = std::make_shared<MapGraphOptions>();
  CLI::App* c = map.add_subcommand(
      "graph",
      "probe the noise-free simulator for the workspace's true topological graph (evaluation ground truth): "
      "nodes = branch/terminal points with arrival heading, edges = (node, decision) -> next node with distance; "
      "routes = least total travel distance within --tau-max steps (step counts kept); see tools/graph/README.md");
  graph::ProbeConfig& p = o->probe;
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--out", o->out, "graph.json to write")->capture_default_str();
  c->add_option("--plot", o->plot, "also draw the map and the graph into this PNG");
  c->add_option("--events-out", o->events_path, "also write every probed event as JSON: pose, kind, node, the event and decision that led to it and the focus (rad) that decision left (tools/analysis/uncertain_pairs.py reads it)");
  c->add_option("--seed", p.seed, "seed of the start poses and the random decisions")->capture_default_str();
  c->add_option("--starts", p.starts, "start poses: the workspace's own + seeded free poses")->capture_default_str();
  c->add_option("--start-clearance", p.start_clearance, "m, clearance of a seeded start pose")->capture_default_str();
  c->add_option("--wander-events", p.wander_events, "events per start under random decisions")->capture_default_str();
  c->add_option("--warmup", p.warmup_events, "first events of each start left out")->capture_default_str();
  c->add_option("--trials", p.trials_per_decision, "trials per (node, decision), at least")->capture_default_str();
  c->add_option("--rounds", p.max_rounds, "rounds of forcing and re-clustering, at most")->capture_default_str();
  c->add_option("--radius", p.cluster.radius, "m, position gate of the clustering and of locate()")->capture_default_str();
  c->add_option("--heading-deg", o->heading_deg, "deg, largest heading deviation within a node and for locate()")->capture_default_str();
  c->add_option("--heading-gap-deg", o->heading_gap_deg, "deg, a gap this wide in the arrival headings at a place splits it into nodes")->capture_default_str();
  c->add_option("--tau-max", o->tau_max, "steps, horizon of the reachable pairs and routes (paper: 15)")->capture_default_str();
  c->add_flag("!--no-routes", o->routes, "leave the all-pairs routes out of graph.json");
  c->add_option("--routes-max-nodes", o->routes_max_nodes, "graphs with more nodes get no min_steps/routes arrays")
      ->capture_default_str();
  c->add_option("--check-pairs", o->check_pairs, "random pairs whose shortest route is executed in the simulator (0: none)")
      ->capture_default_str();
  c->add_option("--tie-margin", p.chain.profile.tie_margin,
                 "m, the sensor driver's profile.tie_margin the graph is made for (must match the run it judges)")
      ->capture_default_str();
  c->add_option("--set", o->set,
                "world_simulator|sensor_driver|branch_detector.param=value: the robot the graph is made for (repeatable)");
  c->add_flag("--quiet", o->quiet, "no progress on stderr");
  set_action(*c, [o] { return run_map_graph(*o); });
}

void add_map_generate_command(CLI::App& map) {
  auto o = std::make_shared<MapGenerateOptions>();
  CLI::App* c = map.add_subcommand(
      "generate",
      "generate random workspaces from a seed (rooms, corridors 0.8-2 m wide, junctions, dead ends, pillars, wall stubs) "
      "as map_server maps DIR/gen-<seed>.yaml + .pgm; see tools/mapgen/README.md");
  c->add_option("--seed", o->seed, "seed of the first map (same seed and size, same files)")
      ->required()
      ->check(seed_digits());
  c->add_option("--size", o->size, "small (~8 x 5 m, 2 x 1 blocks, like the paper's room), medium (~13 m, 3 x 3 blocks) or large (~22 m, 3 x 3 city blocks)")
      ->check(CLI::IsMember({"small", "medium", "large"}))
      ->capture_default_str();
  c->add_option("--count", o->count, "maps, of seeds seed, seed + 1, ...")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--out", o->out, "directory to write into (made if missing)")->required();
  c->add_flag("--png", o->png, "also write gen-<seed>.png, a preview with the start pose (the YAML's start_pose) in red");
  set_action(*c, [o] { return usage_errors_named("map generate", [&] { return run_map_generate(*o); }); });
}

void add_map_wander_check_command(CLI::App& map) {
  auto o = std::make_shared<MapWanderCheckOptions>();
  CLI::App* c = map.add_subcommand(
      "wander-check",
      "wander generated maps with the body chain in-process (simulator, sensor driver, branch detector; no DDS) and "
      "count per map the events, collisions and stuck runs (no event within --max-scans); exit 1 when any map has a "
      "collision or a stuck run");
  c->add_option("--maps", o->maps, "maps, of seeds seed, seed + 1, ...")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--events", o->events, "events wandered per map")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--seed", o->seed, "seed of the first map (also seeds its start pose and decisions)")
      ->check(seed_digits())
      ->capture_default_str();
  c->add_option("--size", o->size, "small, medium or large (as map generate)")
      ->check(CLI::IsMember({"small", "medium", "large"}))
      ->capture_default_str();
  c->add_option("--max-scans", o->max_scans, "scans (0.15 s each) without an event after which a run is stuck")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--set", o->set, "world_simulator|sensor_driver|branch_detector.param=value: the body to check (repeatable)");
  set_action(*c, [o] { return usage_errors_named("map wander-check", [&] { return run_map_wander_check(*o); }); });
}

}  // namespace situated::tools
