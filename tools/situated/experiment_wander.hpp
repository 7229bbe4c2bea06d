#pragma once
// situated experiment wander: the three body services as processes over loopback DDS, in
// lock-step, until N branch events; writes DIR/wander.json and DIR/trajectory.png.
#include <string>
#include <vector>

namespace CLI { class App; }

namespace situated::tools {

struct WanderOptions {
  std::string workspace;          // name or path
  std::string start;              // "x,y,theta" or ""
  int events = 100;               // stop after this many branch/terminal events
  uint64_t seed = 1;
  std::string out = "runs/wander";
  int domain = -1;                // -1: a domain of its own derived from the PID
  bool realtime = false;          // real-time clock instead of lock-step
  double timeout = 600.0;         // s of wall time
  double max_event_gap = 300.0;   // s of simulated time without an event after which the run fails
  bool plot = true;               // make trajectory.png
  double noise_sigma = 0.0;       // m, range-finder noise passed to the simulator
  double slip_sigma = 0.0;        // wheel slip passed to the simulator
  std::vector<std::string> set;   // service.param=value for the body's services
};

int run_wander(const WanderOptions& o);
void add_experiment_wander_command(CLI::App& experiment);

}  // namespace situated::tools
