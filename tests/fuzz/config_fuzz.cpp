// A service's YAML config file, over one parameter of each type (nested maps or dotted keys).
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "situated/service/params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  double speed = 0.3;
  int beams = 24;
  uint32_t units = 12;
  uint64_t seed = 1;
  bool lockstep = false;
  std::string mode = "paper";
  service::Params params;
  params.add("robot.speed", &speed, "m/s");
  params.add("sensor.beams", &beams, "count");
  params.add("net.units", &units, "count");
  params.add("seed", &seed, "random seed");
  params.add("lockstep", &lockstep, "bool");
  params.add("train.mode", &mode, "text");
  const std::string path = fuzz::write_input("config.yaml", {data, size});
  try {
    params.load_yaml_file(path);
    params.to_yaml();
  } catch (const service::ConfigError&) {
  }
  return 0;
}
