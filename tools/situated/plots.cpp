#include "plots.hpp"

#include <cstdlib>
#include <iostream>

#include "situated/launch/process.hpp"

namespace situated::tools {

std::string plots_dir() {
  if (const char* d = std::getenv("SITUATED_PLOTS_DIR"); d && *d) return d;
  return SITUATED_SOURCE_DIR "/tools/plots";
}

bool run_plot(const std::string& script, const std::vector<std::string>& args) {
  constexpr const char* kPython = "/usr/bin/python3";  // Debian's, which has matplotlib
  launch::ProcessSpec spec;
  spec.name = script;
  spec.program = kPython;
  spec.args.push_back(plots_dir() + "/" + script);
  spec.args.insert(spec.args.end(), args.begin(), args.end());
  spec.env.push_back("MPLBACKEND=Agg");
  try {
    launch::Process p(spec);
    const auto rc = p.wait(std::chrono::minutes(5));
    if (rc && *rc == 0) return true;
    std::cerr << "plot " << script << " failed (exit " << (rc ? *rc : -1) << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "plot " << script << " not run: " << e.what() << "\n";
  }
  return false;
}

}  // namespace situated::tools
