#include "situated/launch/restart.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace situated::launch {

RestartPolicy default_restart_policy() { return RestartPolicy{}; }

void validate(const RestartPolicy& p) {
  auto require = [](bool ok, const char* field, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("restart.") + field + ": " + why);
  };
  require(std::isfinite(p.initial_backoff) && p.initial_backoff >= 0.0, "initial_backoff", "must be >= 0 s");
  require(std::isfinite(p.factor) && p.factor >= 1.0, "factor", "must be >= 1");
  require(std::isfinite(p.max_backoff) && p.max_backoff >= p.initial_backoff, "max_backoff", "must be >= initial_backoff");
  require(std::isfinite(p.stable_after) && p.stable_after > 0.0, "stable_after", "must be > 0 s");
  require(p.max_restarts >= 0, "max_restarts", "must be >= 0");
  require(std::isfinite(p.hang_after) && p.hang_after >= 0.0, "hang_after", "must be >= 0 s");
}

RestartTracker::RestartTracker(const RestartPolicy& p) : policy_(p), backoff_(p.initial_backoff) { validate(policy_); }

void RestartTracker::started(double now) { started_at_ = now; }

double RestartTracker::died(double now) {
  // A run that lasted stable_after was a good one: the next failure starts the backoff afresh.
  if (now - started_at_ >= policy_.stable_after) {
    in_a_row_ = 0;
    backoff_ = policy_.initial_backoff;
  }
  if (in_a_row_ >= policy_.max_restarts) return -1.0;
  const double at = now + backoff_;
  backoff_ = std::min(policy_.max_backoff, backoff_ * policy_.factor);
  ++in_a_row_;
  ++total_;
  return at;
}

}  // namespace situated::launch
