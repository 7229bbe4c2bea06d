#pragma once
// situated bench pipeline: ray casting speed on a polygon and a grid map, lock-step scans per
// second through the three body services, and, in the same run, the baseline round trip of
// `ddsperf ping`/`pong` over the same loopback configuration.
namespace CLI { class App; }

namespace situated::tools {
void add_bench_pipeline_command(CLI::App& bench);
}  // namespace situated::tools
