// situator: open-loop situating of section 4.1 over DDS.
#include "situated/situator/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  situator::NodeConfig cfg = situator::default_node_config();
  return service::run_service(
      argc, argv,
      {"situator", "situated situator: /model + /sensory_input -> /situation (open-loop situating)",
       [&](service::Params& p) { situator::declare(p, cfg); }, [&] { situator::validate(cfg.situator); },
       [&](service::Context& ctx) { return situator::run(ctx, cfg); }});
}
