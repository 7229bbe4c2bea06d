// branch_detector: the paper's control and navigation levels (section 3).
#include "situated/branch_detector/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  branch_detector::NodeConfig cfg = branch_detector::default_node_config();
  return service::run_service(
      argc, argv,
      {"branch_detector",
       "situated branch_detector: /range_profile + /odom -> /cmd_motion + /cmd_vel + /branch_event (two-level control)",
       [&](service::Params& p) { branch_detector::declare(p, cfg); },
       [&] { branch_detector::validate(cfg.detector); },
       [&](service::Context& ctx) { return branch_detector::run(ctx, cfg); }});
}
