#pragma once
// Clean shutdown on SIGINT/SIGTERM.

#include <dds/dds.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>
#include <vector>

namespace situated::dds {

// Shutdown on SIGINT/SIGTERM without async-signal-unsafe work in a signal handler.
//
// The constructor blocks SIGINT and SIGTERM in the calling thread and starts a thread that
// sigwait()s for them. Construct it in main before any other thread or Participant, so that
// every thread (DDS's included) inherits the mask and the signal thread is the only one to
// receive them. On a signal, or request(), requested() becomes true and the guard condition
// of every WaitSet attached to this guard is triggered, so their wait() returns false.
// A second signal after shutdown was requested ends the process at once (std::_Exit(128 +
// signal)): the user insists, e.g. when shutting down hangs.
// Not a singleton: main owns it; it must outlive the WaitSets attached to it. The destructor
// stops the signal thread and restores the constructing thread's previous signal mask.
class ShutdownGuard {
 public:
  ShutdownGuard();
  ~ShutdownGuard();
  ShutdownGuard(const ShutdownGuard&) = delete;
  ShutdownGuard& operator=(const ShutdownGuard&) = delete;

  bool requested() const { return requested_.load(std::memory_order_acquire); }
  void request();
  int signal_number() const { return signal_.load(); }  // the signal received, 0 if none

 private:
  friend class WaitSet;
  void add_condition(dds_entity_t guard_condition);
  void remove_condition(dds_entity_t guard_condition);
  void trigger_all();
  void run();

  sigset_t signals_{};
  sigset_t previous_mask_{};
  std::thread::id owner_thread_;
  std::atomic<bool> requested_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::vector<dds_entity_t> conditions_;
  std::thread thread_;
};

}  // namespace situated::dds
