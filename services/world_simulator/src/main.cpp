// world_simulator: the workspace, the simulated YAMABICO and its range finder.
#include "situated/world_simulator/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  world_simulator::NodeConfig cfg = world_simulator::default_node_config();
  return service::run_service(
      argc, argv,
      {"world_simulator",
       "situated world_simulator: workspace + YAMABICO; /cmd_motion or /cmd_vel, /obstacles -> /scan, /odom, /ground_truth, /collision",
       [&](service::Params& p) { world_simulator::declare(p, cfg); },
       [&] { world_simulator::validate(cfg.sim); },
       [&](service::Context& ctx) { return world_simulator::run(ctx, cfg); }});
}
