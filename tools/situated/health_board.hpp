#pragma once
// What the services say of themselves on /health, kept by (host, pid): read by `situated
// status` (one look) and `situated up` (a status line per service as it goes).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "situated/dds/dds.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

class HealthBoard {
 public:
  struct Entry {
    std::string service, ns, host, detail;
    uint32_t pid = 0;
    uint8_t state = 0;
    double uptime = 0.0, stamp = 0.0;  // s, s since the epoch
    uint32_t period_ms = 1000;
  };
  HealthBoard(const dds::Participant& p, const std::string& ns);
  // Takes what arrived (waiting up to wait_ms for something); true when a service's state,
  // pid or detail changed; on_change (when given) sees each new or changed entry.
  bool pump(int wait_ms, const std::function<void(const Entry&)>& on_change = {});
  // "ready", "starting", ..., or "lost" when no heartbeat came for three periods.
  static std::string state_of(const Entry& e, double now);
  // One line per running service (a cleanly stopped one is left out); `extra` adds a column.
  void print(std::FILE* out, const std::map<std::string, std::string>& extra = {}) const;
  // Every service named is there and ready.
  template <class Names>
  bool all_ready(const Names& names) const {
    for (const auto& n : names) {
      bool ok = false;
      for (const auto& [k, e] : seen_) ok = ok || (e.service == n && state_of(e, now()) == "ready");
      if (!ok) return false;
    }
    return true;
  }
  // Every service that has not stopped cleanly is ready.
  bool all_running_ready() const;
  bool empty() const { return seen_.empty(); }
  static double now();

 private:
  std::optional<dds::Reader<msgs::Health>> in_;
  std::optional<dds::WaitSet> ws_;
  std::map<std::pair<std::string, uint32_t>, Entry> seen_;
};

}  // namespace situated::tools
