#pragma once
// What the services say of themselves on /health, kept by the instance each service names
// itself by (not its host and pid: in containers every service is pid 1 on one host name): read
// by `situated status` (one look), `situated up` and `situated scenario` (a status line per
// service as they go).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "situated/dds/dds.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

// The seven services of the system (what `situated up` starts and `situated scenario` drives).
inline const std::vector<std::string>& system_services() {
  static const std::vector<std::string> names{"world_simulator", "sensor_driver", "branch_detector", "kohonen_encoder",
                                              "model_trainer",   "situator",      "chaotic_planner"};
  return names;
}

class HealthBoard {
 public:
  struct Entry {
    std::string service, ns, host, detail;
    std::string instance;  // the service's own id of this run ("host/pid" from a sender without one)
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
  // The names of `names` that have no ready entry.
  template <class Names>
  std::vector<std::string> not_ready(const Names& names) const {
    std::vector<std::string> out;
    for (const auto& n : names)
      if (!all_ready(std::vector<std::string>{n})) out.push_back(n);
    return out;
  }
  // The newest entry of a service that is not stopped (nullptr if none).
  const Entry* find(const std::string& service) const;
  // The entry of the process `pid` of a service that is not stopped (nullptr if none).
  const Entry* find(const std::string& service, uint32_t pid) const;
  // Keeps only the entries of these services (an empty list keeps all).
  void keep_only(const std::vector<std::string>& services);
  bool empty() const { return seen_.empty(); }
  size_t size() const { return seen_.size(); }
  static double now();

 private:
  // Drops a lost entry once a later instance of the same service and namespace reports: a
  // restarted service is listed once.
  void forget_replaced();
  std::optional<dds::Reader<msgs::Health>> in_;
  std::optional<dds::WaitSet> ws_;
  std::vector<std::string> only_;          // keep_only()
  std::map<std::string, Entry> seen_;       // by instance
};

}  // namespace situated::tools
