#include "bench_pipeline.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iostream>
#include <regex>
#include <sstream>

#include "command.hpp"
#include "situated/branch_detector/detector.hpp"
#include "situated/core/random.hpp"
#include "situated/dds/dds.hpp"
#include "situated/geometry/rasterize.hpp"
#include "situated/launch/process.hpp"
#include "situated/sensor_driver/range_profile.hpp"
#include "situated/workspace/workspace.hpp"
#include "situated/world_simulator/sim.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {
struct BenchOptions {
  std::string json_path = "bench_pipeline.json";
  std::string workspace = "paper-room";
  double sim_seconds = 1500.0;  // s of simulated time through the pipeline (10,000 scans)
  int rays = 2000000;           // rays per ray-casting measurement
  double ddsperf_seconds = 6.0; // s of ping/pong
  int domain = -1;
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Rays per second from random free points in random directions, max range 5 m (the paper's).
double rays_per_second(const geometry::World& world, int n, uint64_t seed) {
  Rng rng(seed);
  const geometry::Bounds b = world.bounds();
  std::vector<geometry::Vec2> origins;
  while (origins.size() < 1024) {
    const geometry::Vec2 p(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()));
    if (world.is_free(p, 0.05)) origins.push_back(p);
  }
  std::vector<double> angles(4096);
  for (double& a : angles) a = rng.uniform(-3.14159265, 3.14159265);
  double sink = 0.0;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) sink += world.raycast(origins[static_cast<size_t>(i) & 1023], angles[static_cast<size_t>(i) & 4095], 5.0);
  const double s = seconds_since(t0);
  if (sink < 0) std::cerr << sink;  // keep the loop
  return n / s;
}

// Median of the per-second median round trips printed by `ddsperf ping`.
double ddsperf_rtt_us(int domain, double seconds, const std::string& logdir) {
  const std::string ddsperf = "/usr/bin/ddsperf";
  if (::access(ddsperf.c_str(), X_OK) != 0) throw std::runtime_error("ddsperf not found (package cyclonedds-tools)");
  std::vector<std::string> env;
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::string cfg_file;
  if (!uri || !*uri) {
    cfg_file = logdir + "/cyclonedds-loopback.xml";
    std::ofstream(cfg_file) << dds::loopback_config_xml();
    env.push_back("CYCLONEDDS_URI=file://" + fs::absolute(cfg_file).string());
  }
  const std::string dom = std::to_string(domain);
  const std::string dur = std::to_string(static_cast<int>(seconds));
  // ddsperf's default triggering (a listener), as the services react to data.
  launch::Process pong({"ddsperf pong", ddsperf, {"-i", dom, "-D", std::to_string(static_cast<int>(seconds) + 4), "pong"},
                        logdir + "/ddsperf-pong.log", env});
  const std::string ping_log = logdir + "/ddsperf-ping.log";
  fs::remove(ping_log);
  launch::Process ping({"ddsperf ping", ddsperf,
                        {"-i", dom, "-D", dur, "-Qminmatch:1", "-Qinitwait:5", "ping"}, ping_log, env});
  ping.wait(std::chrono::seconds(static_cast<int>(seconds) + 15));
  ping.stop();
  pong.stop();
  std::ifstream in(ping_log);
  const std::regex re(R"( 50%\s+([0-9.]+)us)");
  std::vector<double> med;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.find(" size ") != std::string::npos && std::regex_search(line, m, re)) med.push_back(std::stod(m[1]));
  }
  if (med.size() > 2) med.erase(med.begin());  // the first second includes discovery
  if (med.empty()) throw std::runtime_error("ddsperf printed no round trips (see " + ping_log + ")");
  std::sort(med.begin(), med.end());
  return med[med.size() / 2];
}

// The three kernels in one process for the same number of scans: the compute part of a cycle.
double compute_us_per_scan(const geometry::World& world, const geometry::Pose2& start, int scans) {
  const world_simulator::SimConfig sc = world_simulator::default_sim_config();
  world_simulator::SimState s = world_simulator::initial_state(sc, start);
  const sensor_driver::ProfileConfig pc = sensor_driver::default_profile_config();
  branch_detector::Detector det(branch_detector::default_detector_config());
  const auto t0 = Clock::now();
  for (int k = 0; k < scans; ++k) {
    const std::vector<float> r = world_simulator::scan(sc, world, s);
    sensor_driver::ScanView v{world_simulator::beam_angle(sc.range_finder, 0), sc.range_finder.arc / (sc.range_finder.beams - 1),
                              sc.range_finder.range_min, sc.range_finder.range_max, r};
    const sensor_driver::Profile p = sensor_driver::make_profile(v, pc);
    const auto out = det.step({s.time, p.angle_min, p.angle_increment, p.ranges, p.profile, p.maxima},
                              {s.odom.x, s.odom.y, s.odom.theta, s.linear});
    world_simulator::set_setpoint(s, out.command);
    world_simulator::step(sc, world, s);
  }
  return 1e6 * seconds_since(t0) / scans;
}

int run_bench(const BenchOptions& o) {
  const std::string logdir = fs::absolute(fs::path(o.json_path).parent_path().empty() ? fs::path(".") : fs::path(o.json_path).parent_path())
                                 .string() + "/bench-pipeline-logs";
  fs::create_directories(logdir);
  const int domain = o.domain >= 0 ? o.domain : 150 + static_cast<int>(getpid() % 80);
  const std::string ws_path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs()).string();
  const workspace::Workspace ws = workspace::load_workspace(ws_path);
  json out{{"workspace", ws.name}};

  std::cerr << "bench pipeline: ray casting...\n";
  constexpr double kGridResolution = 0.05;  // m, the resolution of typical ROS maps
  const geometry::World poly = ws.world;
  if (!ws.world.polygons()) throw std::runtime_error("bench pipeline needs a polygon workspace, got " + ws_path);
  constexpr double kBorder = 0.5;  // m of solid border around the rasterised map
  const geometry::World grid = geometry::World::from_grid(geometry::rasterize(*ws.world.polygons(), kGridResolution, kBorder));
  out["rays_per_s_polygon"] = rays_per_second(poly, o.rays, 1);
  out["rays_per_s_grid"] = rays_per_second(grid, o.rays, 1);
  out["grid_resolution_m"] = kGridResolution;

  // The machine's timing drifts: measure the baseline before and after the pipeline run.
  std::cerr << "bench pipeline: ddsperf ping/pong baseline...\n";
  const double rtt_before = ddsperf_rtt_us(domain, o.ddsperf_seconds, logdir);

  std::cerr << "bench pipeline: lock-step pipeline for " << o.sim_seconds << " s of simulated time...\n";
  const std::string dom = std::to_string(domain + 1);
  const std::string summary = logdir + "/sim_summary.json";
  fs::remove(summary);
  std::vector<launch::Process> procs;
  auto start = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"--domain", dom, "--lockstep", "--log-level", "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    procs.emplace_back(launch::service_spec(name, std::move(args), logdir));
  };
  start("branch_detector", {});
  start("sensor_driver", {});
  start("world_simulator", {"--workspace", ws_path, "--max_sim_time", std::to_string(o.sim_seconds), "--summary_file", summary});
  const auto sim_exit = procs.back().wait(std::chrono::seconds(600));
  for (auto& p : procs) p.stop();
  std::ifstream in(summary);
  if (!sim_exit || !in) throw std::runtime_error("the pipeline run did not finish (logs in " + logdir + ")");
  const json sim = json::parse(in);
  const double steps = sim["steps"].get<double>();
  const double wall = sim["wall_seconds"].get<double>();
  const double cycle_us = 1e6 * wall / steps;
  const geometry::Pose2 start_pose = ws.start.value_or(geometry::Pose2{});
  const double compute_us = compute_us_per_scan(ws.world, start_pose, static_cast<int>(steps));
  std::cerr << "bench pipeline: ddsperf ping/pong baseline again...\n";
  const double rtt_after = ddsperf_rtt_us(domain, o.ddsperf_seconds, logdir);
  const double rtt = 0.5 * (rtt_before + rtt_after);
  out["ddsperf_rtt_us"] = rtt;
  out["ddsperf_rtt_us_before"] = rtt_before;
  out["ddsperf_rtt_us_after"] = rtt_after;
  out["scans"] = steps;
  out["scans_per_s"] = steps / wall;
  out["cycle_us_per_scan"] = cycle_us;
  out["compute_us_per_scan"] = compute_us;
  out["added_latency_us_per_scan"] = std::max(0.0, cycle_us - compute_us);
  out["added_latency_over_rtt"] = out["added_latency_us_per_scan"].get<double>() / rtt;
  out["target_added_latency_over_rtt"] = 3.0;
  std::ofstream(o.json_path) << out.dump(2) << "\n";
  std::cout << out.dump(2) << "\n";
  return 0;
}
}  // namespace

void add_bench_pipeline_command(CLI::App& bench) {
  auto o = std::make_shared<BenchOptions>();  // owned by the action below, which the app keeps
  CLI::App* c = bench.add_subcommand("pipeline", "ray casting, lock-step pipeline scans/s and the ddsperf round trip");
  c->add_option("--json", o->json_path, "write the results here")->capture_default_str();
  c->add_option("--workspace", o->workspace, "polygon workspace (its rasterisation is the grid map)")->capture_default_str();
  c->add_option("--sim-seconds", o->sim_seconds, "s of simulated time through the pipeline")->capture_default_str();
  c->add_option("--rays", o->rays, "rays per ray-casting measurement")->capture_default_str();
  c->add_option("--ddsperf-seconds", o->ddsperf_seconds, "s of ddsperf ping/pong")->capture_default_str();
  c->add_option("--domain", o->domain, "DDS domain (default: from the PID); the pipeline uses domain+1");
  set_action(*c, [o] { return run_bench(*o); });
}

}  // namespace situated::tools
