#pragma once
// situated bench train / situated bench plan: run the benchmark executables of bench/
// (situated_bench_train: situated_rnn's BPTT training against the same training in libtorch;
// situated_bench_plan: a 2,500-iteration CSD plan and the d2 study against plain model steps),
// found next to this binary or in $SITUATED_BIN_DIR, with every argument passed through.
// `situated` itself never links libtorch.
namespace CLI { class App; }

namespace situated::tools {
void add_bench_train_command(CLI::App& bench);
void add_bench_plan_command(CLI::App& bench);
}  // namespace situated::tools
