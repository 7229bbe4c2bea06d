#pragma once
// Figures are drawn by small matplotlib scripts in tools/plots/, run with /usr/bin/python3
// (Debian's python3-matplotlib). A missing interpreter or failing script is reported, never fatal.
#include <string>
#include <vector>

namespace situated::tools {

// Directory of the plot scripts: $SITUATED_PLOTS_DIR, else the source tree's tools/plots.
std::string plots_dir();
// Runs /usr/bin/python3 <plots_dir>/<script> args...; true on success.
bool run_plot(const std::string& script, const std::vector<std::string>& args);

}  // namespace situated::tools
