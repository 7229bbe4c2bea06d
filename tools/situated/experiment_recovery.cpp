#include "experiment_recovery.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "command.hpp"
#include "experiment_common.hpp"
#include "held_robot.hpp"
#include "learn_session.hpp"
#include "plots.hpp"
#include "situated/workspace/workspace.hpp"
#include "true_poses.hpp"
#include "situated/graph/probe.hpp"

namespace situated::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

constexpr int kEventsBetween = 3;  // events of quiet travel between two disturbances

json vec(const learn::Vec& v) { return json(v); }

// The situation of event `seq` under the latest model, if it has arrived.
const learn::Sit* situation(const learn::Observer& obs, uint32_t seq, uint32_t model_version) {
  for (auto it = obs.sits.rbegin(); it != obs.sits.rend(); ++it)
    if (it->seq == seq && it->model_version == model_version) return &*it;
  return nullptr;
}

constexpr double kMargin = 0.05;   // m, searched beyond the disc when it is placed where it clears the walls most

// Where on an edge of the true graph to put the disc: the point of the robot's path along it,
// between 30% and 70% of the way, that clears the walls most.
std::optional<graph::Point> on_edge(const graph::Edge& e, const geometry::World& world, double radius) {
  std::optional<graph::Point> best;
  double best_clear = -1.0;
  const size_t n = e.path.size();
  for (size_t i = n * 3 / 10; i < n * 7 / 10 + 1 && i < n; ++i) {
    const double c = world.clearance(geometry::Vec2(e.path[i].x, e.path[i].y), radius + kMargin);
    if (c > best_clear) {
      best_clear = c;
      best = e.path[i];
    }
  }
  return best;
}

// Whether the one-step prediction of an event was good by the situator's rule: every unit's
// error below its threshold.
bool good_prediction(const learn::Sit& st, double threshold) {
  return std::all_of(st.error.begin(), st.error.end(), [&](double e) { return e < threshold; });
}

// The first event of the run of good predictions that ends at `recovered`, the event at which
// the situator is situated again, but not before `remove`: where the prediction "returns to
// the correct value" (the paper's reading of Fig. 8 b, which has no situated flag).
int64_t correct_again(const learn::Observer& obs, uint32_t version, int64_t recovered, uint32_t remove, double threshold) {
  int64_t s = recovered;
  while (s > static_cast<int64_t>(remove)) {
    const learn::Sit* before = situation(obs, static_cast<uint32_t>(s - 1), version);
    if (before == nullptr || !good_prediction(*before, threshold)) break;
    --s;
  }
  return s;
}

// The situation of event `seq` under `version`, once it is in.
const learn::Sit& situation_of(learn::Observer& obs, ServiceSet& services, uint32_t seq, uint32_t version) {
  obs.pump_until(services, [&] { return situation(obs, seq, version) != nullptr; });
  return *situation(obs, seq, version);
}

// Writes an obstacle command and waits until the simulator has stepped with it, so that it is
// in every scan the robot, released next, moves on. The simulator takes obstacles at each step;
// the robot stands meanwhile and each of its scans is answered at once. Once the simulator has
// the command (acknowledged), a step that began before may still publish; the steps after it
// hold the obstacle. Waiting for kStepsAfter more ground-truth scans than were heard then leaves
// a margin for scans still on their way (in lock-step at most one: each waits for a command).
void send_obstacle(dds::Writer<msgs::Obstacle>& out, const msgs::Obstacle& m, learn::Observer& obs, ServiceSet& services,
                   const TruePoses& truth) {
  constexpr uint64_t kStepsAfter = 3;
  out.write(m);
  if (!out.wait_for_acks(std::chrono::seconds(20))) throw std::runtime_error("the simulator did not take /obstacles");
  obs.pump(services);
  const uint64_t heard = truth.scans_seen();
  obs.pump_until(services, [&] { return truth.scans_seen() >= heard + kStepsAfter; });
}

// One disturbance, with the robot held at every event until the obstacle is gone, so that
// where it is put down and taken away depends on the seed alone.
json disturb(const RecoveryOptions& o, int k, const graph::Graph& g, const geometry::World& world, learn::Observer& obs,
             ServiceSet& services, TruePoses& truth, HeldRobot& robot, dds::Writer<msgs::Obstacle>& obstacle_out,
             double threshold) {
  const uint32_t version = obs.newest_model();
  // Situated first, on the final model, one event at a time (the robot may have reached the
  // event it is first held at before the final model did).
  for (;;) {
    const learn::Sit* st = situation(obs, robot.held(), version);
    if (st != nullptr && st->situated) break;
    robot.go_on(1);
  }
  // The obstacle goes down at the 2nd event after it, on the edge the robot takes from there,
  // and away at the 4th.
  const uint32_t situated_at = robot.held();
  const uint32_t place = situated_at + static_cast<uint32_t>(o.place_after), remove = situated_at + static_cast<uint32_t>(o.remove_at);
  robot.go_on(place - situated_at);
  robot.held();
  const TruePoses::Event& pe = truth.events.at(place);
  const std::optional<int> node = g.locate(*pe.pose);
  const graph::Edge* edge = nullptr;
  if (node) edge = g.edge(*node, g.nodes[static_cast<size_t>(*node)].kind == graph::NodeKind::Terminal ? 0 : pe.decision);
  const std::optional<graph::Point> spot = edge != nullptr ? on_edge(*edge, world, o.radius) : std::nullopt;
  msgs::Obstacle ob{};
  ob.id = static_cast<uint32_t>(k + 1);
  ob.action = msgs::obstacle::kAdd;
  ob.shape = msgs::obstacle::kCircle;
  ob.radius = o.radius;
  if (spot) {
    ob.x = spot->x;
    ob.y = spot->y;
    send_obstacle(obstacle_out, ob, obs, services, truth);
  }
  std::cerr << "  disturbance " << k + 1 << ": from event " << situated_at + 1;
  if (spot) std::cerr << ", obstacle at (" << ob.x << ", " << ob.y << ") after event " << place;
  else std::cerr << ", no edge of the true graph from event " << place << " (node not located): no obstacle";
  robot.go_on(remove - place);
  robot.held();
  if (!spot) {
    std::cerr << "\n";
    robot.go_on(kEventsBetween);
    return json{{"disturbance", k + 1}, {"placed", false}, {"lost", false}, {"recovered", false}, {"steps", json::array()}};
  }
  msgs::Obstacle off{};
  off.id = ob.id;
  off.action = msgs::obstacle::kRemove;
  send_obstacle(obstacle_out, off, obs, services, truth);
  // Until situated again after the removal (having lost it), or max_events.
  constexpr int64_t kNone = -1;
  int64_t lost = kNone, recovered = kNone;  // event numbers
  const uint32_t last = remove + static_cast<uint32_t>(o.max_events);
  for (uint32_t s = place + 1; s <= last && recovered == kNone; ++s) {
    if (s > remove) robot.go_on(1);  // held at s
    const learn::Sit& st = situation_of(obs, services, s, version);
    if (lost == kNone && !st.situated) lost = s;
    if (lost != kNone && s >= remove && st.situated) recovered = s;
  }
  const uint32_t end = recovered != kNone ? static_cast<uint32_t>(recovered) + 2 : last;
  const uint32_t at = robot.held();
  if (end > at) robot.go_on(end - at);
  situation_of(obs, services, end, version);
  json steps = json::array();
  for (uint32_t s = situated_at; s <= end; ++s) {
    const learn::Sit* st = situation(obs, s, version);
    if (st == nullptr) continue;
    double err = 0.0;
    for (double e : st->error) err = std::max(err, e);
    steps.push_back({{"seq", s}, {"p", vec(st->p)}, {"predicted", vec(st->predicted)}, {"max_error", err},
                     {"situated", st->situated}});
  }
  json row{{"disturbance", k + 1},
           {"placed", true},
           {"situated_at", situated_at},
           {"placed_after", place},
           {"removed_at", remove},
           {"obstacle", {{"x", ob.x}, {"y", ob.y}, {"radius", o.radius}, {"node", *node}, {"edge_to", edge->to}}},
           {"lost", lost != kNone},
           {"lost_at", lost != kNone ? json(lost) : json(nullptr)},
           {"recovered", recovered != kNone},
           {"recovered_at", recovered != kNone ? json(recovered) : json(nullptr)},
           {"steps", steps}};
  if (recovered != kNone) {
    const int64_t correct = correct_again(obs, version, recovered, remove, threshold);
    row["correct_again_at"] = correct;
    row["steps_to_correct_after_removal"] = correct - static_cast<int64_t>(remove);
    row["steps_to_recover_after_removal"] = recovered - static_cast<int64_t>(remove);
    row["steps_lost"] = recovered - lost;
  }
  std::cerr << (lost != kNone ? (recovered != kNone ? ", lost at " + std::to_string(lost) + ", situated again at " +
                                                          std::to_string(recovered)
                                                    : ", lost at " + std::to_string(lost) + ", not recovered")
                              : ", situatedness never lost")
            << "\n";
  // Quiet travel before the next one.
  robot.go_on(kEventsBetween);
  return row;
}

json summarise(const json& rows) {
  std::vector<double> after, correct, lost_steps;
  int placed = 0, lost = 0, recovered = 0;
  for (const json& r : rows) {
    if (!r["placed"].get<bool>()) continue;
    ++placed;
    lost += r["lost"].get<bool>() ? 1 : 0;
    if (r.contains("steps_to_recover_after_removal")) {
      ++recovered;
      after.push_back(r["steps_to_recover_after_removal"].get<double>());
      correct.push_back(r["steps_to_correct_after_removal"].get<double>());
      lost_steps.push_back(r["steps_lost"].get<double>());
    }
  }
  auto range = [](const std::vector<double>& v) {
    if (v.empty()) return json(nullptr);
    return json{*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
  };
  return json{{"disturbances", rows.size()},
              {"placed", placed},
              {"lost", lost},
              {"recovered", recovered},
              {"median_steps_to_recover_after_removal", after.empty() ? json(nullptr) : json(median(after))},
              {"range_steps_to_recover_after_removal", range(after)},
              {"median_steps_to_correct_after_removal", correct.empty() ? json(nullptr) : json(median(correct))},
              {"range_steps_to_correct_after_removal", range(correct)},
              {"median_steps_lost", lost_steps.empty() ? json(nullptr) : json(median(lost_steps))},
              {"range_steps_lost", range(lost_steps)}};
}
// "6 placed of 6, 6 lost the situation, 6 regained it; events lost 7.5 [6, 11], events from the
// removal to the prediction correct again 5.5 [4, 9], situated again 6.5 [5, 10]" (medians
// [min, max]) from a summary.
std::string summary_line(const json& s) {
  auto spread = [&](const char* median_key, const char* range_key) {
    const json& m = s[median_key];
    const json& r = s[range_key];
    if (!m.is_number()) return std::string("-");
    std::string out = fixed(m.get<double>(), 1);
    if (r.is_array() && r.size() == 2 && r[0].is_number() && r[1].is_number())
      out += " [" + fixed(r[0].get<double>(), 0) + ", " + fixed(r[1].get<double>(), 0) + "]";
    return out;
  };
  return s["placed"].dump() + " placed of " + s["disturbances"].dump() + ", " + s["lost"].dump() +
         " lost the situation, " + s["recovered"].dump() + " regained it; events lost " +
         spread("median_steps_lost", "range_steps_lost") + ", events from the removal to the prediction correct again " +
         spread("median_steps_to_correct_after_removal", "range_steps_to_correct_after_removal") + ", situated again " +
         spread("median_steps_to_recover_after_removal", "range_steps_to_recover_after_removal");
}

}  // namespace

int run_recovery(const RecoveryOptions& options) {
  RecoveryOptions o = options;
  if (o.place_after < 1 || o.remove_at <= o.place_after) throw std::invalid_argument("--place-after/--remove-at: need 1 <= place < remove");
  const std::string ws_path = workspace::resolve_workspace(o.learn.workspace, workspace::default_search_dirs()).string();
  const workspace::Workspace ws = workspace::load_workspace(ws_path);
  const fs::path out(o.learn.out);
  fs::create_directories(out);
  graph::ProbeConfig probe_cfg = graph::default_probe_config();
  probe_cfg.chain = chain_config_from_sets(o.learn.set);
  const double threshold = situator_config_from_sets(o.learn.set).threshold;
  // The robot wanders freely through the training set and the test travels of the last trial
  // (each at most max_steps + lookahead inputs), and is then held at every event.
  const uint32_t held_through = parse_size_list(o.learn.trials, "--trials", 2).back() +
                                static_cast<uint32_t>(o.learn.tests * (o.learn.max_steps + o.learn.lookahead + 1)) + 10;
  std::cerr << "recovery: probing the true graph of " << ws.name << "\n";
  const graph::ProbeResult probe = graph::probe(ws.world, ws.name, ws.start, probe_cfg);
  const std::vector<uint64_t> seeds = o.learn.seeds.empty() ? std::vector<uint64_t>{o.learn.seed} : parse_seed_range(o.learn.seeds);
  json all_rows = json::array(), per_seed = json::array();
  for (uint64_t seed : seeds) {
    const fs::path dir = o.learn.seeds.empty() ? out : out / ("seed-" + std::to_string(seed));
    fs::create_directories(dir);
    const int domain = experiment_domain(o.learn.domain);
    dds::Participant participant(static_cast<dds_domainid_t>(domain));
    TruePoses truth(participant);
    namespace t = msgs::topics;
    dds::Writer<msgs::Obstacle> obstacle_out(participant, dds::ros_topic_name("", t::kObstacles), t::qos(t::kObstacles, true));
    dds::Writer<msgs::DetectorGate> gate_out(participant, dds::ros_topic_name("", t::kDetectorGate), t::qos(t::kDetectorGate, true));
    learn::Hooks hooks;
    hooks.truth = &truth;  // pumped with every Observer::pump
    hooks.before_robot = [&] { write_gate(gate_out, true, held_through, 0); };
    hooks.after_trials = [&](learn::Observer& obs, ServiceSet& services) {
      if (!obstacle_out.wait_for_matched(1, 20s)) throw std::runtime_error("the simulator does not hear /obstacles");
      HeldRobot robot(obs, services, truth, gate_out, held_through);
      json rows = json::array();
      for (int k = 0; k < o.disturbances; ++k)
        rows.push_back(disturb(o, k, probe.graph, ws.world, obs, services, truth, robot, obstacle_out, threshold));
      return rows;
    };
    json run = learn::run_seed(o.learn, seed, dir, ws_path, participant, domain, hooks);
    json rows = run["after"];
    for (json& r : rows) r["seed"] = seed;
    json result{{"workspace", ws.name},
                {"seed", seed},
                {"settings", {{"disturbances", o.disturbances}, {"place_after", o.place_after}, {"remove_at", o.remove_at},
                              {"radius_m", o.radius}, {"max_events", o.max_events},
                              {"trials", o.learn.trials}, {"recipe", o.learn.recipe}, {"set", o.learn.set}}},
                {"model", run["trials"].back()["mspe"]},
                {"summary", summarise(rows)},
                {"disturbances", rows}};
    std::ofstream(dir / "recovery.json") << result.dump(1) << "\n";
    if (o.figures) run_plot("recovery_plot.py", {(dir / "recovery.json").string(), (dir / "recovery_fig8.png").string()});
    for (const json& r : rows) all_rows.push_back(r);
    per_seed.push_back({{"seed", seed}, {"summary", result["summary"]}});
    std::cout << "seed " << seed << ": " << summary_line(result["summary"]) << "\n";
  }
  if (!o.learn.seeds.empty()) {
    const json s{{"workspace", ws.name}, {"seeds", o.learn.seeds}, {"summary", summarise(all_rows)}, {"per_seed", per_seed}};
    std::ofstream(out / "summary.json") << s.dump(1) << "\n";
    std::cout << "all seeds: " << summary_line(s["summary"]) << "\nwrote " << (out / "summary.json").string() << "\n";
  }
  return 0;
}

void add_experiment_recovery_command(CLI::App& experiment) {
  auto o = std::make_shared<RecoveryOptions>();
  o->learn.trials = "193";
  o->learn.recipe = "improved";
  o->learn.tests = 3;
  o->learn.out = "runs/recovery";
  CLI::App* c = experiment.add_subcommand(
      "recovery",
      "learn, then disturb the situated robot: an obstacle in its way after the 2nd branch, removed at the 4th (Fig. 8); "
      "the robot held at events so that a seed repeats; events to the prediction correct again and to situated again per "
      "disturbance; write recovery.json and recovery_fig8.png");
  c->add_option("--workspace", o->learn.workspace, "workspace name or path")->required();
  c->add_option("--seed", o->learn.seed, "seed of everything random")->capture_default_str();
  c->add_option("--seeds", o->learn.seeds, "A..B: seeds A to B, one sub-folder each, and summary.json");
  c->add_option("--out", o->learn.out, "output directory")->capture_default_str();
  c->add_option("--trials", o->learn.trials, "learning trials first (dataset sizes)")->capture_default_str();
  c->add_option("--tests", o->learn.tests, "test travels per learning trial")->capture_default_str();
  add_recipe_options(*c, o->learn, "training recipe: paper or improved");
  c->add_option("--iterations", o->learn.iterations, "BPTT iterations per training run (paper: 20000)")->capture_default_str();
  c->add_option("--max-runs", o->learn.max_runs, "training runs from fresh weights at most")->capture_default_str();
  c->add_option("--disturbances", o->disturbances, "obstacles per seed")->capture_default_str();
  c->add_option("--place-after", o->place_after, "events after situated at which the obstacle is put down")->capture_default_str();
  c->add_option("--remove-at", o->remove_at, "events after situated at which it is taken away")->capture_default_str();
  c->add_option("--radius", o->radius, "m, radius of the disc obstacle")->capture_default_str();
  c->add_option("--max-events", o->max_events, "events after removal before giving up on recovery")->capture_default_str();
  c->add_option("--set", o->learn.set, "service.param=value for one service (repeatable)");
  c->add_option("--domain", o->learn.domain, "DDS domain (default: one of its own)");
  c->add_option("--timeout", o->learn.timeout, "s of wall time per seed")->capture_default_str();
  c->add_flag("!--no-figures", o->figures, "skip recovery_fig8.png");
  set_action(*c, [o] {
    apply_recipe(o->learn);
    o->learn.plot = false;
    return run_recovery(*o);
  });
}

}  // namespace situated::tools
