#include "scenario.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "command.hpp"
#include "experiment_common.hpp"
#include "experiment_plan.hpp"
#include "health_board.hpp"
#include "learn_session.hpp"
#include "situated/launch/process.hpp"
#include "situated/launch/stop_signal.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Asked to stop (Ctrl-C, SIGTERM) while learning or planning: unwinds to run_scenario, on the
// way a service set of `up` stops every service in the reverse order of their start.
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("stop requested") {}
};

constexpr int kPumpWaitMs = 0;        // the observer's own pump already waits
constexpr double kWaitReportS = 10.0;  // s between "waiting for" lines of `situated scenario`

std::string plan_line(const msgs::Plan& m) {
  std::string program;
  for (uint32_t i = 0; i < m.program._length; ++i) program += m.program._buffer[i] ? '1' : '0';
  static const char* kStatus[] = {"NEW", "CONTINUE", "NONE", "DONE"};
  const char* status = m.status < 4 ? kStatus[m.status] : "?";
  return "plan " + std::to_string(m.id) + " for goal " + std::to_string(m.goal_id) + ": " + status +
         (program.empty() ? "" : " program " + program) + " at event " + std::to_string(m.situation_seq) +
         " (" + std::to_string(static_cast<int>(m.plan_ms)) + " ms)";
}

// Services whose heartbeat stopped while their process runs (stopped by a signal, deadlocked)
// are killed, so that the supervisor restarts them as it restarts a dead one.
void kill_hung(ServiceSet& services, const HealthBoard& board) {
  const std::optional<launch::RestartPolicy>& policy = services.policy();
  if (!policy || policy->hang_after <= 0.0) return;
  const double t = HealthBoard::now();
  for (const ServiceSet::Member& m : services.members()) {
    if (m.pid <= 0) continue;
    const HealthBoard::Entry* e = board.find(m.name, static_cast<uint32_t>(m.pid));
    if (e == nullptr || t - e->stamp <= policy->hang_after) continue;
    services.kill_hung(m.name, m.pid, "no heartbeat for " + std::to_string(static_cast<int>(t - e->stamp)) + " s");
  }
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The clock and the workspace the world simulator says it runs on /health: "lock-step,
// workspace NAME[: waiting for ...]" or "real time, N ms period, workspace NAME"; nullopt while
// it names neither (the skeleton's "starting").
struct SimulatorSays {
  bool lockstep;
  std::string workspace;
};
std::optional<SimulatorSays> simulator_says(const std::string& detail) {
  SimulatorSays s{};
  if (detail.rfind("lock-step", 0) == 0) {
    s.lockstep = true;
  } else if (detail.rfind("real time", 0) == 0) {
    s.lockstep = false;
  } else {
    return std::nullopt;
  }
  const std::string tag = "workspace ";
  if (const size_t at = detail.find(tag); at != std::string::npos) {
    s.workspace = detail.substr(at + tag.size());
    s.workspace = s.workspace.substr(0, s.workspace.find(':'));
  }
  return s;
}

}  // namespace

ScenarioOptions default_scenario_options(const std::string& run_dir) {
  ScenarioOptions o;
  LearnOptions& lo = o.plan.learn;
  lo.out = run_dir;
  lo.workspace = "paper-room";
  lo.recipe = "improved";
  lo.trials = "49,102,193";
  lo.tests = 3;
  lo.domain = 0;
  o.plan.pairs = 3;
  return o;
}

void add_scenario_options(CLI::App& c, ScenarioOptions& o) {
  LearnOptions& lo = o.plan.learn;
  c.add_option("--run-dir", lo.out, "learning.json, planning.json, sequence.json, graph.json go here")->capture_default_str();
  c.add_option("--workspace", lo.workspace, "workspace name or path (.yaml map_server, .txtpb)")->capture_default_str();
  c.add_option("--seed", lo.seed, "seed of everything random")->capture_default_str();
  c.add_option("--domain", lo.domain, "DDS domain id (default 0, or $SITUATED_DOMAIN)")
      ->envname("SITUATED_DOMAIN")
      ->check(CLI::Range(0, static_cast<int>(dds::kMaxLoopbackDomain)))
      ->capture_default_str();
  c.add_option("--trials", lo.trials, "dataset sizes at which the model is retrained (paper: 49,102,193)")->capture_default_str();
  c.add_option("--tests", lo.tests, "test travels per trial (the paper's MSPE; paper: 10)")->capture_default_str();
  add_recipe_options(c, lo, "training recipe: paper or improved");
  c.add_option("--goals", o.plan.pairs, "goals of the scenario (nodes of the true graph, given as sensory images)")
      ->capture_default_str();
  c.add_option("--search", o.plan.search, "planner: csd, sd, random, annealing, exhaustive")->capture_default_str();
  c.add_option("--serve", o.serve, "s to keep serving goals after the scenario (< 0: until Ctrl-C or SIGTERM)")
      ->capture_default_str();
  c.add_option("--status-every", o.status_every, "s between status tables (0: only when a state changes)")
      ->capture_default_str();
  c.add_option("--set", lo.set, "service.param=value for one service (repeatable)");
}

int run_scenario(ScenarioOptions o, const std::optional<launch::RestartPolicy>& launch) {
  const bool attach = !launch.has_value();
  const std::string who = attach ? "scenario" : "up";
  launch::install_stop_signals();
  LearnOptions& lo = o.plan.learn;
  if (lo.domain < 0) throw std::invalid_argument("--domain: must be >= 0");
  if (o.status_every < 0.0) throw std::invalid_argument("--status-every: must be >= 0");
  if (o.plan.pairs < 1) throw std::invalid_argument("--goals: must be >= 1");
  if (lo.tests < 1) throw std::invalid_argument("--tests: must be >= 1");
  parse_size_list(lo.trials, "--trials", 2);
  const workspace::Workspace ws =
      workspace::load_workspace(workspace::resolve_workspace(lo.workspace, workspace::default_search_dirs()).string());
  if (!attach && domain_in_use(lo.domain))
    throw std::runtime_error("DDS domain " + std::to_string(lo.domain) +
                             " is in use: situated services run there (another situated up, or services started by "
                             "hand or by docker compose): stop them, pick --domain, or drive them with `situated "
                             "scenario --domain " + std::to_string(lo.domain) + "`");
  fs::create_directories(lo.out);
  std::cerr << who << ": run directory " << lo.out
            << (attach ? " (learning and planning results)" : " (logs/, state/, learning and planning results)")
            << ", domain " << lo.domain << "; Ctrl-C stops\n";

  ServiceSet* services = nullptr;
  std::optional<dds::Participant> participant;
  std::optional<HealthBoard> board;
  std::optional<dds::Reader<msgs::Plan>> plans;
  bool announced_ready = false;
  auto last_table = std::chrono::steady_clock::now();
  const std::vector<std::string>& names = system_services();
  auto open_board = [&] {
    participant.emplace(static_cast<dds_domainid_t>(lo.domain));
    board.emplace(*participant, "");
    board->keep_only(names);
    namespace t = msgs::topics;
    plans.emplace(*participant, dds::ros_topic_name("", t::kPlan), recorder_qos(t::kPlan, true));
  };

  // run-dir/services.json (up): every service's current PID and restarts (for scripts and tests).
  auto write_members = [&] {
    if (services == nullptr || attach) return;
    json members = json::array();
    for (const ServiceSet::Member& m : services->members())
      members.push_back({{"name", m.name}, {"pid", m.pid}, {"restarts", m.restarts}});
    const fs::path file = fs::path(lo.out) / "services.json";
    std::ofstream(file.string() + ".tmp") << json{{"launcher_pid", getpid()}, {"services", members}}.dump(1) << "\n";
    fs::rename(file.string() + ".tmp", file);
  };
  auto print_status = [&] {
    std::map<std::string, std::string> restarts;
    if (services != nullptr && !attach)
      for (const ServiceSet::Member& m : services->members())
        if (m.restarts > 0 || m.pid < 0)
          restarts[m.name] = "(restarts " + std::to_string(m.restarts) + (m.pid < 0 ? ", waiting to restart)" : ")");
    board->print(stderr, restarts);
    last_table = std::chrono::steady_clock::now();
  };
  // up --view: the live view, started once the services run (so it never holds a lock-step
  // robot), stopped by its PID with the rest.
  std::optional<launch::Process> view;
  auto start_view = [&] {
    if (attach || o.view_port < 0) return;
    const std::string port = std::to_string(o.view_port);
    view.emplace(launch::ProcessSpec{
        "view", launch::find_binary("situated"),
        {"view", "--port", port, "--bind", o.view_bind, "--domain", std::to_string(lo.domain), "--lockstep", "--sim-time",
         "--workspace", lo.workspace, "--sequence", (fs::path(lo.out) / "sequence.json").string(), "--graph",
         (fs::path(lo.out) / "graph.json").string()},
        (fs::path(lo.out) / "logs" / "view.log").string(), {}});
    const std::string log = (fs::path(lo.out) / "logs" / "view.log").string();
    if (o.view_port == 0)
      std::cout << who << ": live view started on a free port: its address is in " << log << std::endl;
    else
      std::cout << who << ": live view at http://" << o.view_bind << ':' << port << "/ (Foxglove: ws://" << o.view_bind
                << ':' << port << "/), log " << log << std::endl;
  };
  auto watch = [&] {
    if (launch::stop_requested()) throw StopRequested();
    if (!board) return;
    const bool changed = board->pump(kPumpWaitMs);
    if (services != nullptr && !attach) kill_hung(*services, *board);
    if (!announced_ready && board->all_ready(names)) {
      announced_ready = true;
      write_members();
      std::cerr << who << ": all " << names.size() << " services ready\n";
      start_view();
      print_status();
    } else if (announced_ready && changed) {
      print_status();
    } else if (o.status_every > 0.0 &&
               std::chrono::steady_clock::now() - last_table > std::chrono::duration<double>(o.status_every)) {
      print_status();
    }
  };
  // Goals given by anyone (`situated goal`) get plans: each is printed until the time is up.
  auto serve = [&](const std::function<void()>& pump, const std::string& sequence_file) {
    std::cout << who << ": serving goals on domain " << lo.domain << (o.serve < 0 ? " until Ctrl-C" : "")
              << ", e.g. `situated goal --domain " << lo.domain << " --event SEQ --sequence " << sequence_file
              << "` (any event the robot met) or `--point X,Y[,YAW] --sequence " << sequence_file
              << "` (a place it met), `situated status --domain " << lo.domain << "`" << std::endl;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.serve < 0 ? 1e9 : o.serve);
    while (!launch::stop_requested() && std::chrono::steady_clock::now() < until) {
      try {
        pump();
      } catch (const StopRequested&) {
        break;  // stop cleanly: the learning and planning results are written on the way out
      }
      plans->take_each([&](const msgs::Plan& m) { std::cout << who << ": " << plan_line(m) << std::endl; });
    }
  };

  PlanExtras extras;
  extras.attach = attach;
  if (attach) {
    // The seven services first, each heard on /health (under lock-step the robot's services wait
    // in "starting" until this run listens), and the simulator's clock.
    open_board();
    auto heard = [&](const std::string& n) {
      const HealthBoard::Entry* e = board->find(n);
      return e != nullptr && HealthBoard::state_of(*e, HealthBoard::now()) != "lost";
    };
    auto missing = [&] {
      std::vector<std::string> m;
      for (const std::string& n : names)
        if (!heard(n)) m.push_back(n);
      return m;
    };
    auto sim_says = [&]() -> std::optional<SimulatorSays> {
      const HealthBoard::Entry* e = board->find("world_simulator");
      return e == nullptr ? std::nullopt : simulator_says(e->detail);
    };
    const auto start = std::chrono::steady_clock::now();
    auto reported = start;
    std::cerr << who << ": waiting for the services on domain " << lo.domain << "\n";
    while (!missing().empty() || !sim_says()) {
      if (launch::stop_requested()) {
        std::cerr << who << ": stopped by signal " << launch::stop_signal() << " while waiting for the services\n";
        return 0;
      }
      board->pump(100);
      const auto now = std::chrono::steady_clock::now();
      const std::vector<std::string> m = missing();
      const std::string what = m.empty() ? "the world simulator's clock" : joined(m);
      if (o.wait >= 0.0 && now - start > std::chrono::duration<double>(o.wait)) {
        std::cerr << who << ": not on domain " << lo.domain << " after " << o.wait << " s: " << what << "\n";
        if (!board->empty()) print_status();
        return kExitFailure;
      }
      if (now - reported > std::chrono::duration<double>(kWaitReportS)) {
        std::cerr << who << ": still waiting for " << what << "\n";
        reported = now;
      }
    }
    std::cerr << who << ": all " << names.size() << " services on domain " << lo.domain << "\n";
    print_status();
    const SimulatorSays sim = *sim_says();
    if (!sim.workspace.empty() && sim.workspace != ws.name)
      throw std::invalid_argument("--workspace: " + ws.name + ", but the world simulator on domain " +
                                  std::to_string(lo.domain) + " runs " + sim.workspace);
    extras.lockstep = sim.lockstep;
    std::cerr << who << ": the services run on the " << (sim.lockstep ? "lock-step" : "real-time") << " clock\n";

    const fs::path done = fs::path(lo.out) / "planning.json";
    if (o.once && fs::exists(done)) {
      // This robot (its state is the services') has run the scenario: its results, then goals.
      std::ifstream in(done);
      const json r = json::parse(in, nullptr, false);
      if (r.is_discarded() || !r.contains("goals"))
        throw std::runtime_error(done.string() + ": not the planning.json of a finished scenario (remove it to run again)");
      for (const json& t : r.value("learning", json::array()))
        std::cout << who << ": earlier run: trial at " << t["samples"] << " samples, MSPE "
                  << fixed(number_or_nan(t["mspe"]), 4) << ", steps to situate "
                  << fixed(number_or_nan(t["avg_steps_to_situate"]), 1)
                  << "\n";
      std::cout << who << ": earlier run: " << planning_line(r) << " (" << done.string() << "; remove it to run the scenario again)" << std::endl;
      // A lock-step branch detector holds the robot until a reader besides the encoder hears
      // /branch_event: this one lets it go (kept, and drained, while serving).
      namespace t = msgs::topics;
      dds::Reader<msgs::BranchEvent> events(*participant, dds::ros_topic_name("", t::kBranchEvent),
                                            dds::QosProfile::reader_for(t::qos(t::kBranchEvent, sim.lockstep)));
      serve([&] {
              watch();
              board->pump(200);
              events.take_each([](const msgs::BranchEvent&) {});
            },
            (fs::path(lo.out) / "sequence.json").string());
      std::cerr << who << ": stopped" << (launch::stop_requested() ? " (signal " + std::to_string(launch::stop_signal()) + ")" : "")
                << "\n";
      return 0;
    }
  }

  extras.on_services = [&](ServiceSet& s) {
    services = &s;
    if (attach) return;
    s.supervise(*launch, [&](const std::string& what) {
      std::cerr << who << ": " << what << std::endl;
      write_members();
    });
    open_board();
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
    serve([&] { obs.pump(s); }, sequence_file.string());
  };

  lo.timeout = 1e9;  // runs as long as it is asked to; a dead service is restarted (by up or by docker)
  int rc = 0;
  try {
    rc = run_plan(o.plan, extras);
  } catch (const StopRequested&) {
    std::cerr << who << ": stopped by signal " << launch::stop_signal() << " before the scenario ended\n";
    return 0;
  }
  if (attach)
    std::cerr << who << ": done; the services go on" << (launch::stop_requested() ? " (signal " + std::to_string(launch::stop_signal()) + ")" : "")
              << "\n";
  else
    std::cerr << who << ": every service stopped" << (launch::stop_requested() ? " (signal " + std::to_string(launch::stop_signal()) + ")" : "")
              << "\n";
  return rc;
}

void add_scenario_command(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>(default_scenario_options("runs/scenario"));
  o->serve = 0.0;
  CLI::App* c = app.add_subcommand(
      "scenario",
      "drive the seven services already running on a domain (started by hand or by docker compose; it starts and "
      "stops none) through the default scenario of `situated up`: learn at 49/102/193 samples with test travels, plan "
      "and execute routes to goals, results printed and written to the run directory; then serve goals for --serve s");
  add_scenario_options(*c, *o);
  c->add_option("--wait", o->wait, "s to wait for the seven services to be on the domain (< 0: as long as it takes)")
      ->capture_default_str();
  c->add_flag("--once", o->once,
              "if the run directory holds the planning.json of an earlier run (the services kept its state), print "
              "it and only serve goals");
  c->footer(
      "The services must run the scenario's robot: the parameters `situated up` gives them (deploy/config/*.yaml "
      "are those). The clock (lock-step or real time) and the workspace are read from the world simulator's "
      "/health. Under lock-step, the branch detector holds the robot until this scenario listens "
      "(branch_detector.wait_event_subscribers 2: the Kohonen encoder and the scenario), the simulator until the "
      "scenario hears /ground_truth (world_simulator.wait_truth_subscribers 1).");
  set_action(*c, [o] {
    apply_recipe(o->plan.learn);
    o->plan.learn.plot = false;
    return run_scenario(*o, std::nullopt);
  });
}

}  // namespace situated::tools
