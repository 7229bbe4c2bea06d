// kohonen_encoder: the Kohonen map of section 3 and the sensory input p of section 4.1.
#include "situated/kohonen_encoder/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  kohonen_encoder::NodeConfig cfg = kohonen_encoder::default_node_config();
  return service::run_service(
      argc, argv,
      {"kohonen_encoder",
       "situated kohonen_encoder: /branch_event -> /sensory_input, with the Kohonen codebook on /codebook",
       [&](service::Params& p) { kohonen_encoder::declare(p, cfg); }, [&] { kohonen_encoder::validate(cfg); },
       [&](service::Context& ctx) { return kohonen_encoder::run(ctx, cfg); }});
}
