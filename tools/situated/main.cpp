// situated: command-line tools for the situated robot system.
//
// Adding a subcommand: write foo.cpp/.hpp with `void add_foo_command(CLI::App&)` that adds
// the subcommand and sets its action with set_action() (see command.hpp), add foo.cpp to
// CMakeLists.txt and call add_foo_command below.

#include "command.hpp"
#include "bench_pipeline.hpp"
#include "bench_train.hpp"
#include "echo.hpp"
#include "experiment_attractor.hpp"
#include "experiment_csd.hpp"
#include "experiment_learn.hpp"
#include "experiment_plan.hpp"
#include "experiment_recovery.hpp"
#include "experiment_retrain.hpp"
#include "experiment_wander.hpp"
#include "map_commands.hpp"
#include "record.hpp"
#include "status.hpp"
#include "goal.hpp"
#include "report.hpp"
#include "scenario.hpp"
#include "security_init.hpp"
#include "up.hpp"
#include "view.hpp"

#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

namespace {

// --security DIR (anywhere on the line) as SITUATED_SECURITY before any subcommand runs: every
// participant of this process and of the services it starts then uses it (dds::Participant).
void export_security(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--security") == 0 && i + 1 < argc) setenv("SITUATED_SECURITY", argv[i + 1], 1);
    else if (std::strncmp(a, "--security=", 11) == 0) setenv("SITUATED_SECURITY", a + 11, 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"situated: tools for the situated mobile-robot system (Cyclone DDS, ROS 2 topics)"};
  app.require_subcommand(1);
  // Options of the whole tool, given before or after the subcommand.
  app.fallthrough();
  std::string security;
  app.add_option("--security", security,
                 "DDS Security: the directory of `situated security init` (env SITUATED_SECURITY); this tool authenticates as "
                 "`situated` (env SITUATED_SECURITY_IDENTITY: another), the services it starts as themselves");
  export_security(argc, argv);

  situated::tools::add_echo_command(app);
  situated::tools::add_status_command(app);
  situated::tools::add_goal_command(app);
  situated::tools::add_up_command(app);
  situated::tools::add_scenario_command(app);
  situated::tools::add_record_command(app);
  situated::tools::add_replay_command(app);
  situated::tools::add_view_command(app);
  CLI::App& map = situated::tools::add_group(app, "map", "Workspaces and maps");
  situated::tools::add_map_show_command(map);
  CLI::App& experiment = situated::tools::add_group(app, "experiment", "Experiments with the services as processes");
  situated::tools::add_experiment_wander_command(experiment);
  situated::tools::add_experiment_learn_command(experiment);
  situated::tools::add_experiment_plan_command(experiment);
  situated::tools::add_experiment_recovery_command(experiment);
  situated::tools::add_experiment_csd_command(experiment);
  situated::tools::add_experiment_attractor_command(experiment);
  situated::tools::add_experiment_retrain_command(experiment);
  CLI::App& bench = situated::tools::add_group(app, "bench", "Benchmarks (ratios against baselines measured in the same run)");
  situated::tools::add_bench_pipeline_command(bench);
  situated::tools::add_bench_train_command(bench);
  situated::tools::add_bench_plan_command(bench);
  situated::tools::add_report_command(app);
  situated::tools::add_security_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "situated: " << e.what() << '\n';
    return situated::tools::kExitFailure;
  }
  return 0;
}
