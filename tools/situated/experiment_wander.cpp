#include "experiment_wander.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "experiment_common.hpp"
#include "plots.hpp"
#include "situated/dds/dds.hpp"
#include "situated/launch/process.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {
// FNV-1a 64 over the bytes of the event sequence.
struct Fnv {
  uint64_t h = 0xcbf29ce484222325ull;
  void add(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 0x100000001b3ull;
    }
  }
  template <class T>
  void add(const T& v) { add(&v, sizeof v); }
};
// The robot made no event for `gap` simulated seconds: where it is and its last contact.
std::string stuck_message(double gap, const std::array<double, 4>& pose, const std::optional<std::array<double, 4>>& contact) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "no event in " << gap << " s of simulated time (t_sim " << pose[0] << " s): the robot is at (" << pose[1] << ", "
    << pose[2] << ") heading " << pose[3] << " rad; ";
  if (contact)
    s << "last contact at (" << (*contact)[1] << ", " << (*contact)[2] << ") at t_sim " << (*contact)[0] << " s, "
      << static_cast<int>((*contact)[3]) << " contacts in all";
  else
    s << "no contact";
  s << " (--max-event-gap)";
  return s.str();
}
}  // namespace

int run_wander(const WanderOptions& o) {
  const std::string ws_path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs()).string();
  const workspace::Workspace ws = workspace::load_workspace(ws_path);  // fails early on a bad map
  for (const std::string& entry : o.set) {
    if (!is_body_service(parse_set_entry(entry).service))
      throw std::invalid_argument("--set " + entry + ": wander runs only world_simulator, sensor_driver and branch_detector");
  }
  (void)chain_config_from_sets(o.set);  // a bad parameter or value fails here, naming the entry
  fs::create_directories(fs::path(o.out) / "logs");
  const int domain = experiment_domain(o.domain);
  const std::string seed = std::to_string(o.seed);
  const bool ls = !o.realtime;

  dds::Participant participant(static_cast<dds_domainid_t>(domain));
  namespace t = msgs::topics;
  auto keep_all = [&](std::string_view topic) { return recorder_qos(topic, ls); };
  dds::Reader<msgs::BranchEvent> ev_in(participant, dds::ros_topic_name("", t::kBranchEvent), keep_all(t::kBranchEvent));
  dds::Reader<msgs::Odometry> gt_in(participant, dds::ros_topic_name("", t::kGroundTruth), keep_all(t::kGroundTruth));
  dds::Reader<msgs::RangeProfile> prof_in(participant, dds::ros_topic_name("", t::kRangeProfile), keep_all(t::kRangeProfile));
  dds::Reader<msgs::Collision> coll_in(participant, dds::ros_topic_name("", t::kCollision), keep_all(t::kCollision));
  dds::WaitSet waitset(participant);
  waitset.attach(ev_in);
  waitset.attach(gt_in);

  const std::string summary = (fs::path(o.out) / "sim_summary.json").string();
  fs::remove(summary);
  std::vector<std::string> sim_args{"--workspace", ws_path, "--seed", seed, "--summary_file", summary, "--wait_truth_subscribers", "1",
                                    "--range_finder.noise_sigma", std::to_string(o.noise_sigma),
                                    "--slip_sigma", std::to_string(o.slip_sigma)};
  if (!o.start.empty()) sim_args.insert(sim_args.end(), {"--start", o.start});

  std::cerr << "wander: " << ws.name << " (" << ws_path << "), " << o.events << " events, seed " << o.seed
            << ", domain " << domain << (ls ? ", lock-step" : ", real time") << "\n";
  ServiceSet services(o.out, domain, ls);
  services.start("branch_detector", service_args(o.set, "branch_detector", {"--seed", seed, "--wait_event_subscribers", "1"}));
  services.start("sensor_driver", service_args(o.set, "sensor_driver", {}));
  services.start("world_simulator", service_args(o.set, "world_simulator", sim_args));

  struct Ev {
    uint32_t seq;
    uint8_t kind, decision, source;
    float distance;
    double stamp;
    std::vector<float> profile;  // the range profile the event was detected on
  };
  std::vector<Ev> events;
  std::vector<std::array<double, 4>> traj;  // t, x, y, yaw
  std::vector<std::vector<float>> flow;     // one profile per scan (downsampled later)
  std::vector<double> flow_t;
  Fnv digest;
  const auto wall0 = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> first_scan;
  std::chrono::steady_clock::time_point last_event_wall = wall0;
  int last_report = 0;
  std::string failure;
  std::optional<std::array<double, 4>> last_contact;  // t, x, y, count

  auto take_ground_truth = [&] {
    gt_in.take_each([&](const msgs::Odometry& m) {
      if (!first_scan) first_scan = std::chrono::steady_clock::now();
      traj.push_back({msgs::from_stamp(m.header.stamp), m.pose.pose.position.x, m.pose.pose.position.y,
                      msgs::yaw_of(m.pose.pose.orientation)});
    });
  };
  while (static_cast<int>(events.size()) < o.events) {
    waitset.wait(200ms);
    take_ground_truth();
    prof_in.take_each([&](const msgs::RangeProfile& m) {
      flow.emplace_back(m.profile._buffer, m.profile._buffer + m.profile._length);
      flow_t.push_back(msgs::from_stamp(m.header.stamp));
    });
    ev_in.take_each([&](const msgs::BranchEvent& m) {
      if (static_cast<int>(events.size()) >= o.events) return;
      events.push_back({m.seq, m.kind, m.decision, m.decision_source, m.travel_distance, msgs::from_stamp(m.header.stamp),
                        std::vector<float>(m.profile._buffer, m.profile._buffer + m.profile._length)});
      digest.add(m.seq);
      digest.add(m.kind);
      digest.add(m.decision);
      digest.add(m.decision_source);
      digest.add(m.travel_distance);
      digest.add(m.header.stamp.sec);
      digest.add(m.header.stamp.nanosec);
      digest.add(m.profile._buffer, sizeof(float) * m.profile._length);
      last_event_wall = std::chrono::steady_clock::now();
    });
    coll_in.take_each([&](const msgs::Collision& m) {
      last_contact = {msgs::from_stamp(m.header.stamp), m.x, m.y, static_cast<double>(m.count)};
    });
    if (!traj.empty()) {
      const double since = events.empty() ? traj.front()[0] : events.back().stamp;
      if (traj.back()[0] - since > o.max_event_gap) {
        failure = stuck_message(o.max_event_gap, traj.back(), last_contact);
        break;
      }
    }
    const int n = static_cast<int>(events.size());
    if (n >= last_report + 10 || n == o.events) {
      std::cerr << "  " << n << "/" << o.events << " events, t_sim " << (traj.empty() ? 0.0 : traj.back()[0]) << " s\n";
      last_report = n - n % 10;
    }
    failure = services.failure();
    if (!failure.empty()) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() > o.timeout) {
      failure = "timeout after " + std::to_string(o.timeout) + " s with " + std::to_string(events.size()) + " events";
      break;
    }
  }
  // The last pass took events whose ground truth may have arrived after that pass took
  // /ground_truth (a slow pass, a backlog): take it until it reaches the last event's time.
  const auto drain_until = std::chrono::steady_clock::now() + 5s;
  while (failure.empty() && !events.empty() && (traj.empty() || traj.back()[0] < events.back().stamp - 1e-9) &&
         std::chrono::steady_clock::now() < drain_until) {
    waitset.wait(50ms);
    take_ground_truth();
  }
  const double wall = std::chrono::duration<double>(last_event_wall - first_scan.value_or(wall0)).count();
  // The simulator writes its summary when it stops.
  services.stop();
  json sim = json::object();
  if (std::ifstream in(summary); in) sim = json::parse(in, nullptr, false);
  if (!failure.empty()) {
    std::cerr << "wander: failed: " << failure << " (logs in " << (fs::path(o.out) / "logs").string() << ")\n";
    return 1;
  }

  const double t_end = events.back().stamp;
  size_t scans = 0;
  for (const auto& p : traj) scans += p[0] <= t_end + 1e-9 ? 1 : 0;
  // The path up to the last event, from the ground truth of each scan: the simulator's own count
  // runs on until it is stopped, by however many steps that takes.
  double path_m = 0.0;
  for (size_t i = 1; i < traj.size() && traj[i][0] <= t_end + 1e-9; ++i)
    path_m += std::hypot(traj[i][1] - traj[i - 1][1], traj[i][2] - traj[i - 1][2]);
  int branches = 0, terminals = 0;
  json evj = json::array();
  auto pose_at = [&](double st) {
    // Ground truth at the event's scan time.
    for (const auto& p : traj)
      if (std::abs(p[0] - st) < 1e-6) return std::array<double, 3>{p[1], p[2], p[3]};
    return std::array<double, 3>{NAN, NAN, NAN};
  };
  for (const Ev& e : events) {
    (e.kind == msgs::branch_event::kTerminal ? terminals : branches)++;
    const auto xy = pose_at(e.stamp);
    evj.push_back({{"seq", e.seq}, {"kind", e.kind == msgs::branch_event::kTerminal ? "terminal" : "branch"},
                   {"decision", e.decision}, {"source", e.source}, {"travel_distance", e.distance}, {"stamp", e.stamp},
                   {"x", xy[0]}, {"y", xy[1]}, {"yaw", xy[2]}, {"profile", e.profile}});
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(digest.h));
  const uint64_t collisions = sim.value("collisions", uint64_t{0});
  json out{{"workspace", ws.name},
           {"workspace_path", ws_path},
           {"seed", o.seed},
           {"clock", ls ? "lockstep" : "realtime"},
           {"domain", domain},
           {"events", events.size()},
           {"branch_events", branches},
           {"terminal_events", terminals},
           {"collisions", collisions},
           {"sim_seconds", t_end},
           {"wall_seconds", wall},
           {"scans", scans},
           {"scans_per_wall_second", wall > 0 ? static_cast<double>(scans) / wall : 0.0},
           {"event_digest", hex},
           {"path_m", path_m},
           {"event_list", evj}};
  {
    std::ofstream f(fs::path(o.out) / "wander.json");
    f << out.dump(2) << "\n";
  }
  if (o.plot) {
    json traj_j = json::array();
    for (const auto& p : traj)
      if (p[0] <= t_end + 1e-9) traj_j.push_back({p[0], p[1], p[2]});
    json flow_j = json::array();
    for (size_t i = 0; i < flow.size(); ++i)
      if (flow_t[i] <= t_end + 1e-9) flow_j.push_back({{"t", flow_t[i]}, {"profile", flow[i]}});
    json data{{"trajectory", traj_j}, {"flow", flow_j}, {"map", workspace::occupancy_json(ws, 0.02)}};
    const auto data_path = fs::path(o.out) / "trajectory_data.json";
    std::ofstream(data_path) << data.dump() << "\n";
    run_plot("wander_plot.py", {data_path.string(), (fs::path(o.out) / "wander.json").string(),
                                (fs::path(o.out) / "trajectory.png").string()});
  }
  std::cout << "events " << events.size() << " (branch " << branches << ", terminal " << terminals << "), collisions "
            << collisions << ", sim " << t_end << " s, wall " << wall << " s, " << out["scans_per_wall_second"].get<double>()
            << " scans/s, digest " << hex << "\n";
  std::cout << "wrote " << (fs::path(o.out) / "wander.json").string() << "\n";
  return collisions == 0 ? 0 : 3;
}

void add_experiment_wander_command(CLI::App& experiment) {
  auto o = std::make_shared<WanderOptions>();  // owned by the action below, which the app keeps
  CLI::App* c = experiment.add_subcommand("wander", "wander a workspace under random branching; write wander.json + trajectory.png");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--events", o->events, "stop after this many branch/terminal events")->capture_default_str();
  c->add_option("--seed", o->seed, "seed of the wandering policy, noise and picked start")->capture_default_str();
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--start", o->start, "start pose x,y,theta (m, m, rad)");
  c->add_option("--domain", o->domain, "DDS domain (default: one of its own from the PID)");
  c->add_flag("--realtime", o->realtime, "real-time clock (150 ms per scan) instead of lock-step");
  c->add_option("--timeout", o->timeout, "s of wall time before giving up")->capture_default_str();
  c->add_option("--max-event-gap", o->max_event_gap, "s of simulated time without an event after which the run fails, naming the pose and the last contact")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--noise", o->noise_sigma, "m, Gaussian range noise of the simulator")->capture_default_str();
  c->add_option("--slip", o->slip_sigma, "wheel slip fraction of the simulator")->capture_default_str();
  c->add_flag("!--no-plot", o->plot, "skip trajectory.png");
  c->add_option("--set", o->set, "world_simulator|sensor_driver|branch_detector.param=value (repeatable)");
  set_action(*c, [o] { return run_wander(*o); });
}

}  // namespace situated::tools
