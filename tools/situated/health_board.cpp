#include "health_board.hpp"

#include <algorithm>
#include <chrono>

#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"

namespace situated::tools {

HealthBoard::HealthBoard(const dds::Participant& p, const std::string& ns) {
  namespace t = msgs::topics;
  dds::QosProfile q = dds::QosProfile::reader_for(t::qos(t::kHealth, false));
  in_.emplace(p, dds::ros_topic_name(ns, t::kHealth), q);
  ws_.emplace(p);
  ws_->attach(*in_);
}

double HealthBoard::now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool HealthBoard::pump(int wait_ms, const std::function<void(const Entry&)>& on_change) {
  ws_->wait(std::chrono::milliseconds(wait_ms));
  bool changed = false;
  in_->take_each([&](const msgs::Health& m) {
    Entry e{m.service ? m.service : "", m.ns ? m.ns : "", m.host ? m.host : "", m.detail ? m.detail : "",
            m.instance ? m.instance : "", m.pid, m.state, m.uptime, msgs::from_stamp(m.header.stamp),
            m.heartbeat_period_ms};
    if (e.instance.empty()) e.instance = e.host + "/" + std::to_string(e.pid);
    if (!only_.empty() && std::find(only_.begin(), only_.end(), e.service) == only_.end()) return;
    auto it = seen_.find(e.instance);
    const bool news = it == seen_.end() || it->second.state != e.state || it->second.detail != e.detail;
    changed = changed || news;
    seen_[e.instance] = e;
    if (news && on_change) on_change(e);
  });
  forget_replaced();
  return changed;
}

void HealthBoard::forget_replaced() {
  const double t = now();
  auto started = [](const Entry& e) { return e.stamp - e.uptime; };
  for (auto it = seen_.begin(); it != seen_.end();) {
    const Entry& old = it->second;
    const bool replaced = state_of(old, t) == "lost" &&
                          std::any_of(seen_.begin(), seen_.end(), [&](const auto& kv) {
                            const Entry& e = kv.second;
                            return e.service == old.service && e.ns == old.ns && started(e) > started(old) &&
                                   state_of(e, t) != "lost";
                          });
    it = replaced ? seen_.erase(it) : std::next(it);
  }
}

std::string HealthBoard::state_of(const Entry& e, double now) {
  std::string state = msgs::health::state_name(e.state);
  if (e.state != msgs::health::kStopped && now - e.stamp > 3.0 * e.period_ms / 1000.0) state = "lost";
  return state;
}

bool HealthBoard::all_running_ready() const {
  const double t = now();
  for (const auto& [key, e] : seen_) {
    const std::string state = state_of(e, t);
    if (state != "stopped" && state != "ready") return false;
  }
  return true;
}

const HealthBoard::Entry* HealthBoard::find(const std::string& service) const {
  const Entry* best = nullptr;
  for (const auto& [key, e] : seen_)
    if (e.service == service && e.state != msgs::health::kStopped && (best == nullptr || e.uptime < best->uptime)) best = &e;
  return best;
}

const HealthBoard::Entry* HealthBoard::find(const std::string& service, uint32_t pid) const {
  for (const auto& [key, e] : seen_)
    if (e.service == service && e.pid == pid && e.state != msgs::health::kStopped) return &e;
  return nullptr;
}

void HealthBoard::keep_only(const std::vector<std::string>& services) {
  only_ = services;
  if (only_.empty()) return;
  for (auto it = seen_.begin(); it != seen_.end();)
    it = std::find(only_.begin(), only_.end(), it->second.service) == only_.end() ? seen_.erase(it) : std::next(it);
}

void HealthBoard::print(std::FILE* out, const std::map<std::string, std::string>& extra) const {
  const double t = now();
  std::fprintf(out, "%-18s %-9s %8s  %-12s %9s  %s\n", "SERVICE", "STATE", "PID", "HOST", "UPTIME", "DETAIL");
  for (const auto& [key, e] : seen_) {
    const std::string state = state_of(e, t);
    if (state == "stopped") continue;  // a clean exit: not running any more
    const std::string name = e.ns.empty() ? e.service : e.ns + "/" + e.service;
    auto x = extra.find(e.service);
    std::fprintf(out, "%-18s %-9s %8u  %-12s %8.0fs  %s%s\n", name.c_str(), state.c_str(), e.pid, e.host.c_str(),
                 e.uptime + (t - e.stamp), e.detail.c_str(), x == extra.end() ? "" : ("  " + x->second).c_str());
  }
  std::fflush(out);
}

}  // namespace situated::tools
