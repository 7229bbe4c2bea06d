#pragma once
// situated up: the whole system as processes on loopback DDS, supervised (a service that dies
// is restarted with backoff), a status line per service, logs in the run directory; runs the
// default scenario (scenario.hpp: wander, learn, then plan and execute routes to goals, results
// printed) and keeps serving goals until Ctrl-C or SIGTERM, then stops everything in order.
namespace CLI { class App; }

namespace situated::tools {
void add_up_command(CLI::App& app);
}  // namespace situated::tools
