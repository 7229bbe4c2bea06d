#include "up.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "command.hpp"
#include "experiment_common.hpp"
#include "experiment_plan.hpp"
#include "health_board.hpp"
#include "learn_session.hpp"
#include "situated/launch/restart.hpp"
#include "situated/launch/stop_signal.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Asked to stop (Ctrl-C, SIGTERM) while learning or planning: unwinds to run_up, on the way
// the service set stops every service in the reverse order of their start.
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("stop requested") {}
};

struct UpOptions {
  PlanOptions plan;                  // the scenario: learning trials, then goals
  double serve = -1.0;               // s to keep serving goals after the scenario (< 0: until Ctrl-C/SIGTERM)
  double status_every = 30.0;        // s between status tables (0: only when a state changes)
  launch::RestartPolicy restart = launch::default_restart_policy();
};

constexpr int kPumpWaitMs = 0;              // the observer's own pump already waits
constexpr double kServePollS = 0.2;         // s, how often serving looks at the services and /plan

std::string plan_line(const msgs::Plan& m) {
  std::string program;
  for (uint32_t i = 0; i < m.program._length; ++i) program += m.program._buffer[i] ? '1' : '0';
  static const char* kStatus[] = {"NEW", "CONTINUE", "NONE", "DONE"};
  const char* status = m.status < 4 ? kStatus[m.status] : "?";
  return "plan " + std::to_string(m.id) + " for goal " + std::to_string(m.goal_id) + ": " + status +
         (program.empty() ? "" : " program " + program) + " at event " + std::to_string(m.situation_seq) +
         " (" + std::to_string(static_cast<int>(m.plan_ms)) + " ms)";
}

int run_up(UpOptions o) {
  launch::install_stop_signals();
  LearnOptions& lo = o.plan.learn;
  if (lo.domain < 0) throw std::invalid_argument("--domain: must be >= 0");
  if (domain_in_use(lo.domain))
    throw std::runtime_error("DDS domain " + std::to_string(lo.domain) +
                             " is in use (another situated up, or services started by hand): stop them or pick --domain");
  fs::create_directories(lo.out);
  std::cerr << "up: run directory " << lo.out << " (logs/, state/, learning and planning results), domain "
            << lo.domain << "; Ctrl-C stops\n";

  ServiceSet* services = nullptr;
  std::optional<dds::Participant> participant;
  std::optional<HealthBoard> board;
  std::optional<dds::Reader<msgs::Plan>> plans;
  bool announced_ready = false;
  auto last_table = std::chrono::steady_clock::now();
  const std::vector<std::string> names{"world_simulator", "sensor_driver",   "branch_detector", "kohonen_encoder",
                                       "model_trainer",   "situator",        "chaotic_planner"};

  // run-dir/services.json: every service's current PID and restarts (for scripts and tests).
  auto write_members = [&] {
    json members = json::array();
    for (const ServiceSet::Member& m : services->members())
      members.push_back({{"name", m.name}, {"pid", m.pid}, {"restarts", m.restarts}});
    const fs::path file = fs::path(lo.out) / "services.json";
    std::ofstream(file.string() + ".tmp") << json{{"launcher_pid", getpid()}, {"services", members}}.dump(1) << "\n";
    fs::rename(file.string() + ".tmp", file);
  };
  auto print_status = [&] {
    std::map<std::string, std::string> restarts;
    for (const ServiceSet::Member& m : services->members())
      if (m.restarts > 0 || m.pid < 0)
        restarts[m.name] = "(restarts " + std::to_string(m.restarts) + (m.pid < 0 ? ", waiting to restart)" : ")");
    board->print(stderr, restarts);
    last_table = std::chrono::steady_clock::now();
  };
  auto watch = [&] {
    if (launch::stop_requested()) throw StopRequested();
    if (!board) return;
    const bool changed = board->pump(kPumpWaitMs);
    if (!announced_ready && board->all_ready(names)) {
      announced_ready = true;
      write_members();
      std::cerr << "up: all " << names.size() << " services ready\n";
      print_status();
    } else if (announced_ready && changed) {
      print_status();
    } else if (o.status_every > 0.0 &&
               std::chrono::steady_clock::now() - last_table > std::chrono::duration<double>(o.status_every)) {
      print_status();
    }
  };

  PlanExtras extras;
  extras.on_services = [&](ServiceSet& s) {
    services = &s;
    s.supervise(o.restart, [&](const std::string& what) {
      std::cerr << "up: " << what << std::endl;
      write_members();
    });
    participant.emplace(static_cast<dds_domainid_t>(lo.domain));
    board.emplace(*participant, "");
    namespace t = msgs::topics;
    plans.emplace(*participant, dds::ros_topic_name("", t::kPlan), recorder_qos(t::kPlan, true));
  };
  extras.on_pump = watch;
  extras.after_goals = [&](learn::Observer& obs, ServiceSet& s) {
    plans->take_each([](const msgs::Plan&) {});  // the scenario's own plans were reported already
    // The robot's own sequence so far: any of its events can be a goal (`situated goal --event`).
    const fs::path sequence_file = fs::path(lo.out) / "sequence.json";
    // With the workspace and the robot's --set entries, `situated goal --point X,Y` can probe the
    // true graph the poses are read on.
    const std::string ws_path = workspace::resolve_workspace(lo.workspace, workspace::default_search_dirs()).string();
    std::ofstream(sequence_file) << learn::sequence_document(learn::sequence_json(obs), ws_path, lo.set).dump() << "\n";
    std::cout << "up: serving goals on domain " << lo.domain << (o.serve < 0 ? " until Ctrl-C" : "")
              << ", e.g. `situated goal --domain " << lo.domain << " --event SEQ --sequence "
              << sequence_file.string() << "` (any event the robot met) or `--point X,Y[,YAW] --sequence "
              << sequence_file.string() << "` (a place it met), "
              << "`situated status --domain " << lo.domain << "`" << std::endl;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.serve < 0 ? 1e9 : o.serve);
    while (!launch::stop_requested() && std::chrono::steady_clock::now() < until) {
      try {
        obs.pump(s);
      } catch (const StopRequested&) {
        break;  // stop cleanly: the learning and planning results are written on the way out
      }
      plans->take_each([](const msgs::Plan& m) { std::cout << "up: " << plan_line(m) << std::endl; });
    }
  };

  lo.timeout = 1e9;  // a launcher runs as long as it is asked to; a dead service is restarted
  int rc = 0;
  try {
    rc = run_plan(o.plan, extras);
  } catch (const StopRequested&) {
    std::cerr << "up: stopped by signal " << launch::stop_signal() << " before the scenario ended\n";
    return 0;
  }
  std::cerr << "up: every service stopped" << (launch::stop_requested() ? " (signal " + std::to_string(launch::stop_signal()) + ")" : "")
            << "\n";
  return rc;
}

}  // namespace

void add_up_command(CLI::App& app) {
  auto o = std::make_shared<UpOptions>();
  LearnOptions& lo = o->plan.learn;
  lo.out = "runs/up";
  lo.workspace = "paper-room";
  lo.recipe = "improved";
  lo.trials = "49,102,193";
  lo.tests = 3;
  lo.domain = 0;
  o->plan.pairs = 3;
  CLI::App* c = app.add_subcommand(
      "up",
      "start every service on loopback DDS (lock-step), supervised: restart with backoff, status lines, logs in the "
      "run directory; run the default scenario (wander, learn at 49/102/193 samples, then plan and execute routes to "
      "goals, results printed) and keep serving goals until Ctrl-C or SIGTERM");
  c->add_option("--run-dir", lo.out, "logs/<service>.log, state/, learning.json, planning.json go here")->capture_default_str();
  c->add_option("--workspace", lo.workspace, "workspace name or path (.yaml map_server, .txtpb)")->capture_default_str();
  c->add_option("--seed", lo.seed, "seed of everything random")->capture_default_str();
  c->add_option("--domain", lo.domain, "DDS domain id (default 0, or $SITUATED_DOMAIN)")->envname("SITUATED_DOMAIN")
      ->capture_default_str();
  c->add_option("--trials", lo.trials, "dataset sizes at which the model is retrained (paper: 49,102,193)")->capture_default_str();
  c->add_option("--tests", lo.tests, "test travels per trial (the paper's MSPE; paper: 10)")->capture_default_str();
  c->add_option("--recipe", lo.recipe, "training recipe: paper or improved")->capture_default_str();
  c->add_option("--goals", o->plan.pairs, "goals of the scenario (nodes of the true graph, given as sensory images)")
      ->capture_default_str();
  c->add_option("--search", o->plan.search, "planner: csd, sd, random, annealing, exhaustive")->capture_default_str();
  c->add_option("--serve", o->serve, "s to keep serving goals after the scenario (< 0: until Ctrl-C or SIGTERM)")
      ->capture_default_str();
  c->add_option("--status-every", o->status_every, "s between status tables (0: only when a state changes)")
      ->capture_default_str();
  c->add_option("--restart-max", o->restart.max_restarts, "restarts in a row of a dying service before giving up")
      ->capture_default_str();
  c->add_option("--restart-backoff", o->restart.initial_backoff, "s before the first restart (doubles, at most 30 s)")
      ->capture_default_str();
  c->add_option("--set", lo.set, "service.param=value for one service (repeatable)");
  set_action(*c, [o] {
    apply_recipe(o->plan.learn);
    o->plan.learn.plot = false;
    return run_up(*o);
  });
}

}  // namespace situated::tools
