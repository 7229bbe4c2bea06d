#include "up.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "learn_session.hpp"
#include "scenario.hpp"
#include "situated/workspace/workspace.hpp"
#include "situated/launch/restart.hpp"

namespace situated::tools {

void add_up_command(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>(default_scenario_options("runs/up"));
  auto restart = std::make_shared<launch::RestartPolicy>(launch::default_restart_policy());
  CLI::App* c = app.add_subcommand(
      "up",
      "start every service on loopback DDS (lock-step), supervised: restart with backoff, status lines, logs in the "
      "run directory; run the default scenario (wander, learn at 49/102/193 samples, then plan and execute routes to "
      "goals, results printed) and keep serving goals until Ctrl-C or SIGTERM");
  add_scenario_options(*c, *o);
  c->add_option("--restart-max", restart->max_restarts, "restarts in a row of a dying service before giving up")
      ->capture_default_str();
  c->add_option("--restart-backoff", restart->initial_backoff, "s before the first restart (doubles, at most 30 s)")
      ->capture_default_str();
  c->add_option("--hang-after", restart->hang_after,
                "s without a heartbeat on /health after which a running service counts as hung: it is killed and "
                "restarted (0: never)")
      ->capture_default_str();
  c->add_option("--view", o->view_port,
                 "also start `situated view` on this port once the services run: the robot live in a browser at "
                 "http://127.0.0.1:PORT/ and in Foxglove (ws://127.0.0.1:PORT/); 0: any free port (see logs/view.log)")
      ->check(CLI::Range(0, 65535));
  c->add_option("--view-bind", o->view_bind,
                "address the view listens on (another than loopback opens the robot's topics and /goal to that network)")
      ->capture_default_str();
  auto print = std::make_shared<bool>(false);
  c->add_flag("--print-services", *print,
              "print each service's parameters as up would start it (one line each: NAME --param value ...; besides "
              "--domain and --lockstep) and exit");
  c->footer(
      "Refuses a domain where situated services run already (their /health); readers such as `situated echo` do not "
      "count. `situated scenario` drives services started otherwise (by hand, by docker compose) the same way.");
  set_action(*c, [o, restart, print] {
    apply_recipe(o->plan.learn);
    o->plan.learn.plot = false;
    if (*print) {
      const LearnOptions& lo = o->plan.learn;
      const std::string ws_path = workspace::resolve_workspace(lo.workspace, workspace::default_search_dirs()).string();
      for (const learn::ServiceCommand& s : learn::service_commands(lo, lo.seed, lo.out, ws_path,
                                                                    {{"chaotic_planner", planner_args(o->plan)}})) {
        std::cout << s.name;
        for (const std::string& a : s.args) std::cout << ' ' << (a.empty() ? "\"\"" : a);
        std::cout << '\n';
      }
      return 0;
    }
    return run_scenario(*o, *restart);
  });
}

}  // namespace situated::tools
