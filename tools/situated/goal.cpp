#include "goal.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "command.hpp"
#include "experiment_common.hpp"
#include "goal_point.hpp"
#include "situated/dds/dds.hpp"
#include "situated/graph/probe.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace {
struct GoalOptions {
  dds_domainid_t domain = 0;
  std::string ns;
  std::string p;          // "v1,v2,..."
  int64_t event = -1;     // a sequence number of --sequence
  std::string sequence;   // learning.json of `situated experiment learn`, sequence.json of `situated up`
  std::string point;      // "X,Y[,YAW]": the node of the true graph there, its image in --sequence
  std::string graph;      // graph.json of `situated map graph` (default: probe the sequence's workspace)
  std::string workspace;  // the workspace to probe (default: the sequence's)
  bool dry_run = false;   // print p_d, publish nothing
  bool cancel = false;
  uint32_t id = 0;        // 0: from the clock
  double wait = 5.0;      // s for a planner and a detector to hear it
};

std::vector<float> parse_p(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, "--p");
  if (v.empty()) throw std::invalid_argument("--p: no values");
  for (double x : v)
    if (!std::isfinite(static_cast<float>(x))) throw std::invalid_argument("--p: " + std::to_string(x) + " is out of range");
  return {v.begin(), v.end()};
}

nlohmann::json read_sequence_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--sequence: cannot read " + path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(path + ": not JSON");
  return j;
}

std::vector<float> p_of_event(const std::string& path, int64_t seq) {
  for (const RecordedEvent& e : recorded_events(read_sequence_file(path), path))
    if (e.seq == seq) return {e.p.begin(), e.p.end()};
  throw std::invalid_argument(path + ": no event " + std::to_string(seq) + " in 'sequence'");
}

// The true graph the point is read on: --graph, or a probe of the workspace the sequence was
// recorded in, with the robot of that run (its --set entries).
graph::Graph graph_for(const GoalOptions& o, const nlohmann::json& doc) {
  if (!o.graph.empty()) {
    std::ifstream in(o.graph);
    if (!in) throw std::invalid_argument("--graph: cannot read " + o.graph);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) throw std::invalid_argument(o.graph + ": not JSON");
    try {
      return graph::graph_from_json(j);
    } catch (const std::exception& e) {
      throw std::invalid_argument(o.graph + ": " + e.what());
    }
  }
  std::string ws = o.workspace;
  if (ws.empty()) ws = doc.value("workspace_path", doc.value("workspace", std::string()));
  if (ws.empty()) throw std::invalid_argument(o.sequence + " names no workspace: give --workspace W or --graph graph.json");
  std::vector<std::string> sets;
  if (doc.contains("options") && doc["options"].contains("set")) sets = doc["options"]["set"].get<std::vector<std::string>>();
  else if (doc.contains("set")) sets = doc["set"].get<std::vector<std::string>>();
  const std::string path = workspace::resolve_workspace(ws, workspace::default_search_dirs()).string();
  const workspace::Workspace w = workspace::load_workspace(path);
  graph::ProbeConfig cfg = graph::default_probe_config();
  cfg.chain = chain_config_from_sets(sets);
  std::cerr << "goal: probing the true graph of " << w.name << " (--graph graph.json skips this)" << std::endl;
  return graph::probe(w.world, w.name, w.start, cfg).graph;
}

int run_goal(const GoalOptions& o) {
  msgs::Goal g{};
  g.id = o.id != 0 ? o.id
                   : static_cast<uint32_t>(std::chrono::system_clock::now().time_since_epoch() / std::chrono::milliseconds(1));
  if (g.id == 0) g.id = 1;
  g.active = !o.cancel;
  std::vector<float> p;
  std::string source = "cancel";
  if (!o.cancel) {
    const int modes = (o.p.empty() ? 0 : 1) + (o.event >= 0 ? 1 : 0) + (o.point.empty() ? 0 : 1);
    if (modes != 1) throw std::invalid_argument("give exactly one of --p, --event, --point (or --cancel)");
    if (!o.p.empty()) {
      p = parse_p(o.p);
      source = "p " + o.p;
    } else if (!o.point.empty()) {
      if (o.sequence.empty()) throw std::invalid_argument("--point needs --sequence (the robot's recorded travel)");
      const PointQuery q = parse_point(o.point);
      const nlohmann::json doc = read_sequence_file(o.sequence);
      const std::vector<RecordedEvent> events = recorded_events(doc, o.sequence);
      const graph::Graph truth = graph_for(o, doc);
      const PointGoal pg = goal_at_point(truth, q, events);
      p.assign(pg.p.begin(), pg.p.end());
      const graph::Node& n = truth.nodes.at(static_cast<size_t>(pg.node));
      source = "point " + o.point + ": node " + std::to_string(pg.node) + " at (" + fixed(n.x, 2) + ", " + fixed(n.y, 2) +
               ") heading " + fixed(n.heading, 2) + " rad, mean of " + std::to_string(pg.events) + " events (spread " +
               fixed(pg.spread, 3) + ")";
    } else {
      if (o.sequence.empty()) throw std::invalid_argument("--event needs --sequence learning.json");
      p = p_of_event(o.sequence, o.event);
      source = "event " + std::to_string(o.event) + " of " + o.sequence;
    }
  }
  if (o.dry_run) {
    std::cout << "goal (" << source << "), not published (--dry-run)\np_d";
    for (size_t i = 0; i < p.size(); ++i) std::cout << (i == 0 ? " " : ",") << p[i];
    std::cout << "\n";
    return 0;
  }
  msgs::borrow(g.p, p);
  g.source = source.data();
  dds::Participant participant(o.domain);
  dds::Writer<msgs::Goal> w(participant, dds::ros_topic_name(o.ns, msgs::topics::kGoal),
                            msgs::topics::qos(msgs::topics::kGoal, false));
  // Latched: late joiners get it too; waiting for the planner and the detector makes sure the
  // ones running now have it before this process (and its history) goes.
  const bool heard = w.wait_for_matched(2, std::chrono::milliseconds(static_cast<int>(o.wait * 1000)));
  w.write(g);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::cout << "goal " << g.id << (o.cancel ? " cancelled" : " (" + source + ")") << " on domain " << o.domain
            << (heard ? "" : " (fewer than 2 readers: is the planner running?)") << "\n";
  return heard ? 0 : kExitFailure;
}
}  // namespace

void add_goal_command(CLI::App& app) {
  auto o = std::make_shared<GoalOptions>();
  CLI::App* c = app.add_subcommand("goal", "give the chaotic planner a goal (its sensory image p_d) on /goal");
  add_domain_option(*c, o->domain);
  c->add_option("--namespace", o->ns, "ROS namespace of the robot");
  c->add_option("--p", o->p, "p_d directly: v1,v2,... (P values)");
  c->add_option("--event", o->event, "p_d of this event of --sequence");
  c->add_option("--point", o->point,
                 "p_d at a point of the workspace (evaluation): X,Y[,YAW] in m, m, rad; the node of the true graph there "
                 "and the mean input the robot met at it in --sequence");
  c->add_option("--sequence", o->sequence,
                "the robot's recorded travel: learning.json of situated experiment learn or sequence.json of situated up");
  c->add_option("--graph", o->graph, "--point: graph.json of situated map graph (default: probe the sequence's workspace)");
  c->add_option("--workspace", o->workspace, "--point: the workspace to probe (default: the one the sequence names)");
  c->add_flag("--dry-run", o->dry_run, "print p_d and publish nothing");
  c->add_flag("--cancel", o->cancel, "cancel the active goal");
  c->add_option("--id", o->id, "goal id (default: from the clock)");
  c->add_option("--wait", o->wait, "s to wait for the planner and the branch detector")->capture_default_str();
  set_action(*c, [o] { return run_goal(*o); });
}

}  // namespace situated::tools
