#pragma once
// The default scenario of the system, one code path for every way the services come up: the
// robot wanders, the model is learned at 49, 102 and 193 samples with test travels after each
// (Table 1), then goals are planned and executed (results printed, and written to the run
// directory), then goals are served until Ctrl-C or SIGTERM (or for --serve s).
//   situated scenario   drives the seven services already running on a domain (started by hand,
//                       by docker compose, ...): it starts and stops none of them
//   situated up         starts the seven services itself, supervised (up.cpp), then the same
#include <optional>
#include <string>

#include "experiment_plan.hpp"
#include "situated/launch/restart.hpp"

namespace CLI { class App; }

namespace situated::tools {

struct ScenarioOptions {
  PlanOptions plan;            // the learning trials, then the goals
  double serve = -1.0;         // s to keep serving goals after the scenario (< 0: until Ctrl-C/SIGTERM)
  double status_every = 30.0;  // s between status tables (0: only when a state changes)
  // situated up only: start `situated view` on this port (its page and Foxglove WebSocket) once
  // the services are ready, on view_bind; -1: no view.
  int view_port = -1;
  std::string view_bind = "127.0.0.1";
  // situated scenario only:
  double wait = -1.0;          // s to wait for the seven services to be on the domain (< 0: as long as it takes)
  bool once = false;           // the run directory holds planning.json already: print it, only serve
};

// The defaults both commands share (paper-room, improved recipe, trials 49,102,193, 3 tests, 3 goals).
ScenarioOptions default_scenario_options(const std::string& run_dir);
// The options both commands share on the command line.
void add_scenario_options(CLI::App& c, ScenarioOptions& o);

// launch: `situated up` (start the services, supervised by this policy); nullopt: `situated
// scenario` (drive the services running on o.plan.learn.domain).
int run_scenario(ScenarioOptions o, const std::optional<launch::RestartPolicy>& launch);

void add_scenario_command(CLI::App& app);

}  // namespace situated::tools
