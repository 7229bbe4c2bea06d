#pragma once
// Waiting for data on several readers, a wake-up or shutdown.

#include "situated/dds/reader.hpp"

#include <dds/dds.h>

#include <chrono>
#include <vector>

namespace situated::dds {

class Participant;
class ShutdownGuard;

// A DDS waitset with its own guard condition. Move-only.
class WaitSet {
 public:
  // Registers the guard condition with `guard` (if given), which must outlive this WaitSet.
  explicit WaitSet(const Participant& participant, ShutdownGuard* guard = nullptr);
  ~WaitSet();
  WaitSet(WaitSet&& other) noexcept;
  WaitSet& operator=(WaitSet&& other) noexcept;
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;

  // Attaches a read condition on any sample state: wait() returns while the reader holds
  // samples, so take them before waiting again.
  template <class T>
  void attach(const Reader<T>& reader) {
    attach_reader(reader.handle());
  }
  void attach_reader(dds_entity_t reader);  // the same for a reader handle (type-erased readers)

  // Blocks until data is available on an attached reader, wake() is called, or the timeout
  // passes. Returns false if shutdown has been requested, true otherwise.
  bool wait(std::chrono::nanoseconds timeout);
  void wake();  // thread-safe

  dds_entity_t handle() const { return waitset_; }

 private:
  void reset() noexcept;

  ShutdownGuard* guard_ = nullptr;
  dds_entity_t waitset_ = 0;
  dds_entity_t guard_condition_ = 0;
  std::vector<dds_entity_t> read_conditions_;
};

}  // namespace situated::dds
