#include "situated/dds/waitset.hpp"

#include "situated/dds/error.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/shutdown.hpp"

#include <utility>

namespace situated::dds {

WaitSet::WaitSet(const Participant& participant, ShutdownGuard* guard) {
  try {
    waitset_ = check(dds_create_waitset(participant.handle()), "dds_create_waitset");
    guard_condition_ =
        check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition");
    check(dds_waitset_attach(waitset_, guard_condition_, guard_condition_),
          "dds_waitset_attach(guard condition)");
  } catch (...) {
    reset();
    throw;
  }
  guard_ = guard;
  if (guard_ != nullptr) guard_->add_condition(guard_condition_);
}

WaitSet::~WaitSet() { reset(); }

WaitSet::WaitSet(WaitSet&& other) noexcept
    : guard_(std::exchange(other.guard_, nullptr)),
      waitset_(std::exchange(other.waitset_, 0)),
      guard_condition_(std::exchange(other.guard_condition_, 0)),
      read_conditions_(std::move(other.read_conditions_)) {}

WaitSet& WaitSet::operator=(WaitSet&& other) noexcept {
  if (this != &other) {
    reset();
    guard_ = std::exchange(other.guard_, nullptr);
    waitset_ = std::exchange(other.waitset_, 0);
    guard_condition_ = std::exchange(other.guard_condition_, 0);
    read_conditions_ = std::move(other.read_conditions_);
  }
  return *this;
}

void WaitSet::reset() noexcept {
  if (guard_ != nullptr && guard_condition_ > 0) guard_->remove_condition(guard_condition_);
  guard_ = nullptr;
  // Deleting the waitset detaches everything. A read condition is gone already if its reader
  // was deleted first; dds_delete then just reports that.
  if (waitset_ > 0) dds_delete(waitset_);
  for (const dds_entity_t condition : read_conditions_) dds_delete(condition);
  if (guard_condition_ > 0) dds_delete(guard_condition_);
  waitset_ = 0;
  guard_condition_ = 0;
  read_conditions_.clear();
}

void WaitSet::attach_reader(dds_entity_t reader) {
  const dds_entity_t condition =
      check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
  const dds_return_t rc = dds_waitset_attach(waitset_, condition, reader);
  if (rc < 0) {
    dds_delete(condition);
    check(rc, "dds_waitset_attach(read condition)");
  }
  read_conditions_.push_back(condition);
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  if (guard_ != nullptr && guard_->requested()) return false;
  const dds_duration_t reltimeout = timeout.count() < 0 ? 0 : timeout.count();
  check(dds_waitset_wait(waitset_, nullptr, 0, reltimeout), "dds_waitset_wait");
  bool triggered = false;
  dds_take_guardcondition(guard_condition_, &triggered);  // consume a wake()
  return !(guard_ != nullptr && guard_->requested());
}

void WaitSet::wake() { check(dds_set_guardcondition(guard_condition_, true), "dds_set_guardcondition"); }

}  // namespace situated::dds
