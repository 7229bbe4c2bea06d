#include "map_commands.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>

#include "command.hpp"
#include "experiment_common.hpp"
#include "plots.hpp"
#include "situated/graph/graph.hpp"
#include "situated/graph/probe.hpp"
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
                    {"from_event", e.from_event}, {"decision", e.decision}});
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
}  // namespace

void add_map_show_command(CLI::App& map) {
  auto o = std::make_shared<MapShowOptions>();  // owned by the action below, which the app keeps
  CLI::App* c = map.add_subcommand("show", "write a workspace as nav_msgs/OccupancyGrid JSON (width, height, resolution, origin, data)");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--json", o->json_path, "output file ('-' or none: stdout)");
  c->add_option("--resolution", o->resolution, "m per cell when rasterising a polygon workspace")->capture_default_str();
  set_action(*c, [o] { return run_map_show(*o); });

  add_map_graph_command(map);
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
  c->add_option("--events-out", o->events_path, "also write every probed event (pose, kind, node) as JSON");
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

}  // namespace situated::tools
