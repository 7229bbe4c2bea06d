#include "situated/dds/shutdown.hpp"

#include <pthread.h>

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace situated::dds {

ShutdownGuard::ShutdownGuard() : owner_thread_(std::this_thread::get_id()) {
  sigemptyset(&signals_);
  sigaddset(&signals_, SIGINT);
  sigaddset(&signals_, SIGTERM);
  if (const int rc = pthread_sigmask(SIG_BLOCK, &signals_, &previous_mask_); rc != 0) {
    throw std::system_error(rc, std::generic_category(), "ShutdownGuard: pthread_sigmask");
  }
  try {
    thread_ = std::thread([this] { run(); });  // inherits the mask: SIGINT, SIGTERM blocked
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
    throw;
  }
}

ShutdownGuard::~ShutdownGuard() {
  stopping_.store(true);
  pthread_kill(thread_.native_handle(), SIGTERM);  // wakes sigwait(): blocked in that thread
  thread_.join();
  if (std::this_thread::get_id() == owner_thread_) {
    pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
  }
}

void ShutdownGuard::run() {
  for (;;) {
    int sig = 0;
    if (sigwait(&signals_, &sig) != 0) continue;
    if (stopping_.load()) return;
    if (requested()) {
      // A second signal while shutting down: the user insists, leave now.
      std::_Exit(128 + sig);
    }
    signal_.store(sig);
    request();
  }
}

void ShutdownGuard::request() {
  requested_.store(true, std::memory_order_release);
  trigger_all();
}

void ShutdownGuard::trigger_all() {
  std::lock_guard lock(mutex_);
  for (const dds_entity_t condition : conditions_) dds_set_guardcondition(condition, true);
}

void ShutdownGuard::add_condition(dds_entity_t guard_condition) {
  std::lock_guard lock(mutex_);
  conditions_.push_back(guard_condition);
  if (requested()) dds_set_guardcondition(guard_condition, true);
}

void ShutdownGuard::remove_condition(dds_entity_t guard_condition) {
  std::lock_guard lock(mutex_);
  conditions_.erase(std::remove(conditions_.begin(), conditions_.end(), guard_condition),
                    conditions_.end());
}

}  // namespace situated::dds
