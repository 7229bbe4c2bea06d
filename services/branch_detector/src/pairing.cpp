#include "situated/branch_detector/pairing.hpp"

#include <cmath>
#include <utility>

namespace situated::branch_detector {

namespace {
constexpr double kSameStamp = 1e-6;  // s
}

void Pairing::add_odom(double stamp, const Odometry& o) {
  odoms_.push_back({stamp, o});
  while (odoms_.size() > cfg_.odom_history) odoms_.pop_front();
}

void Pairing::add_profile(PendingProfile p, double now) {
  if (pending_.empty()) pending_since_ = now;
  pending_.push_back(std::move(p));
}

const Pairing::StampedOdom* Pairing::find(double stamp) const {
  const StampedOdom* match = nullptr;
  for (const StampedOdom& so : odoms_)
    if (std::abs(so.stamp - stamp) < kSameStamp) match = &so;
  return match;
}

std::vector<Paired> Pairing::ready(double now) {
  std::vector<Paired> out;
  while (!pending_.empty()) {
    const StampedOdom* match = find(pending_.front().stamp);
    const double waited = now - pending_since_;
    if (!match && cfg_.lockstep && waited < cfg_.odom_wait) break;
    if (!match && odoms_.empty() && !cfg_.lockstep) break;  // nothing to go by yet
    Paired p;
    p.exact = match != nullptr;
    p.waited = match ? 0.0 : waited;
    if (match) p.odom = match->odom;
    else if (!odoms_.empty()) p.odom = odoms_.back().odom;
    p.profile = std::move(pending_.front());
    pending_.pop_front();
    pending_since_ = now;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace situated::branch_detector
