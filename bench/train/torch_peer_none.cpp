// The libtorch peer when the benchmark is built without libtorch (find_package(Torch) failed or
// SITUATED_BENCH_LIBTORCH=OFF): it only says so.
#include "torch_peer.hpp"

#include <stdexcept>

namespace situated::bench_train {

namespace {
[[noreturn]] void unavailable() {
  throw std::runtime_error("situated_bench_train was built without libtorch");
}
}  // namespace

bool peer_available() { return false; }
std::string peer_description() {
  return "libtorch unavailable (not found at configure time; install libtorch-dev, e.g. "
         "deploy/install-deps.sh --bench, and configure again)";
}
void peer_single_thread() {}
int peer_threads() { return 0; }
PeerGradient peer_gradient(const PeerProblem&, bool) { unavailable(); }
PeerTraining peer_train(const PeerProblem&, int, int, bool) { unavailable(); }

}  // namespace situated::bench_train
