// model_trainer: learns the forward model of section 4.1 from the sensory-motor samples.
#include "situated/model_trainer/node.hpp"

int main(int argc, char** argv) {
  using namespace situated;
  model_trainer::NodeConfig cfg = model_trainer::default_node_config();
  return service::run_service(
      argc, argv,
      {"model_trainer", "situated model_trainer: /sensory_input -> /model (the RNN forward model, BPTT)",
       [&](service::Params& p) { model_trainer::declare(p, cfg); }, [&] { model_trainer::validate(cfg); },
       [&](service::Context& ctx) { return model_trainer::run(ctx, cfg); }});
}
