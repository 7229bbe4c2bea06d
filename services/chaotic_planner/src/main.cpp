// chaotic_planner: motor programs to a goal through the forward model (sections 4.2-4.3) over DDS.
#include "situated/chaotic_planner/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  chaotic_planner::NodeConfig cfg = chaotic_planner::default_node_config();
  return service::run_service(
      argc, argv,
      {"chaotic_planner", "situated chaotic_planner: /model + /situation + /goal -> /plan (chaotic steepest descent)",
       [&](service::Params& p) { chaotic_planner::declare(p, cfg); }, [&] { chaotic_planner::validate(cfg); },
       [&](service::Context& ctx) { return chaotic_planner::run(ctx, cfg); }});
}
