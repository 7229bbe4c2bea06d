// sensor_driver: turns any LaserScan stream into the paper's angular range profile.
#include "situated/sensor_driver/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  sensor_driver::NodeConfig cfg = sensor_driver::default_node_config();
  return service::run_service(argc, argv,
                              {"sensor_driver",
                               "situated sensor_driver: /scan (LaserScan) -> /range_profile (RangeProfile)",
                               [&](service::Params& p) { sensor_driver::declare(p, cfg); },
                               [&] { sensor_driver::validate(cfg.profile); },
                               [&](service::Context& ctx) { return sensor_driver::run(ctx, cfg); }});
}
