#include "situated/launch/stop_signal.hpp"

#include <csignal>
#include <cstdlib>

namespace situated::launch {

namespace {
// Signal handlers can only reach static storage: this is the flag, set by the handler alone.
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_signal != 0) std::_Exit(128 + sig);  // a second signal while stopping: leave now
  g_signal = sig;
}
}  // namespace

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_signal != 0; }
int stop_signal() { return static_cast<int>(g_signal); }

}  // namespace situated::launch
