#pragma once
// situated bench train: runs the training benchmark situated_bench_train (situated_rnn's BPTT
// training against the same training in libtorch, bench/train/), found next to this binary or in
// $SITUATED_BIN_DIR, with every argument passed through. `situated` itself never links libtorch.
namespace CLI { class App; }

namespace situated::tools {
void add_bench_train_command(CLI::App& bench);
}  // namespace situated::tools
