#include "situated/branch_detector/gate.hpp"

#include <stdexcept>

namespace situated::branch_detector {

EventGate::EventGate(double plan_wait) : plan_wait_(plan_wait) {
  if (!(plan_wait >= 0.0)) throw std::invalid_argument("branch_detector.plan_wait: must be >= 0 s");
}

void EventGate::on_goal(uint32_t id, bool active) {
  goal_active_ = active;
  goal_id_ = active ? id : 0;
  if (!active) awaiting_.reset();
  if (pending_ && expected(pending_->goal_id)) {
    const Release r = *pending_;
    pending_.reset();
    release(r);
  }
}

void EventGate::on_gate(bool enabled, uint32_t through, uint32_t goal_id) {
  enabled_ = enabled;
  pending_.reset();
  if (!enabled_) {
    held_at_.reset();
    through_.reset();
    return;
  }
  const Release r{through, goal_id};
  if (!expected(goal_id)) {
    pending_ = r;
    return;
  }
  release(r);
}

void EventGate::release(const Release& r) {
  through_ = r.through;
  if (held_at_ && *held_at_ <= r.through) held_at_.reset();
}

void EventGate::on_plan(uint32_t situation_seq) {
  if (awaiting_ && *awaiting_ == situation_seq) awaiting_.reset();
}

bool EventGate::on_event(uint32_t seq, double now) {
  if (enabled_ && (!through_ || seq > *through_)) held_at_ = seq;
  const bool await = goal_active_ && plan_wait_ > 0.0;
  if (await) {
    awaiting_ = seq;
    deadline_ = now + plan_wait_;
  }
  return await;
}

bool EventGate::expected(uint32_t goal_id) const { return goal_id == 0 ? !goal_active_ : goal_active_ && goal_id_ == goal_id; }

EventGate::Check EventGate::check(double now) {
  Check c;
  if (awaiting_ && now > deadline_) {
    awaiting_.reset();
    c.plan_timed_out = true;
  }
  c.hold = holding();
  return c;
}

}  // namespace situated::branch_detector
