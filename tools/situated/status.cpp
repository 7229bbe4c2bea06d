#include "status.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "command.hpp"
#include "situated/dds/dds.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

namespace {
struct StatusOptions {
  dds_domainid_t domain = 0;
  std::string ns;
  double wait = 1.5;  // s: the latched states arrive at once, a heartbeat within 1 s
};

struct Entry {
  std::string service, ns, host, detail;
  uint32_t pid = 0;
  uint8_t state = 0;
  double uptime = 0.0, stamp = 0.0;
  uint32_t period_ms = 1000;
};

int run_status(const StatusOptions& o) {
  dds::Participant participant(o.domain);
  namespace t = msgs::topics;
  // Keyless: every service writes the same instance, so the reader keeps many samples, not 1.
  dds::QosProfile q = dds::QosProfile::reader_for(t::qos(t::kHealth, false));
  q.depth = 1024;
  dds::Reader<msgs::Health> in(participant, dds::ros_topic_name(o.ns, t::kHealth), q);
  dds::WaitSet ws(participant);
  ws.attach(in);
  std::map<std::pair<std::string, uint32_t>, Entry> seen;  // by (host, pid)
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.wait));
  while (std::chrono::steady_clock::now() < until) {
    ws.wait(std::chrono::milliseconds(100));
    in.take_each([&](const msgs::Health& m) {
      Entry e{m.service ? m.service : "", m.ns ? m.ns : "", m.host ? m.host : "", m.detail ? m.detail : "",
              m.pid, m.state, m.uptime, msgs::from_stamp(m.header.stamp), m.heartbeat_period_ms};
      seen[{e.host, e.pid}] = e;
    });
  }
  if (seen.empty()) {
    std::cout << "no service on domain " << o.domain << (o.ns.empty() ? "" : " namespace " + o.ns) << "\n";
    return kExitFailure;
  }
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  bool all_ready = true;
  std::printf("%-18s %-9s %8s  %-12s %9s  %s\n", "SERVICE", "STATE", "PID", "HOST", "UPTIME", "DETAIL");
  for (const auto& [key, e] : seen) {
    std::string state = msgs::health::state_name(e.state);
    const double age = now - e.stamp;
    if (e.state != msgs::health::kStopped && age > 3.0 * e.period_ms / 1000.0) state = "lost";
    if (state == "stopped") continue;  // a clean exit: not running any more
    all_ready = all_ready && state == "ready";
    const std::string name = e.ns.empty() ? e.service : e.ns + "/" + e.service;
    std::printf("%-18s %-9s %8u  %-12s %8.0fs  %s\n", name.c_str(), state.c_str(), e.pid, e.host.c_str(), e.uptime + age,
                e.detail.c_str());
  }
  return all_ready ? 0 : 3;
}
}  // namespace

void add_status_command(CLI::App& app) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* c = app.add_subcommand("status", "one line per running service (from /health); exit 0 when all are ready");
  add_domain_option(*c, o->domain);
  c->add_option("--namespace", o->ns, "ROS namespace of the robot");
  c->add_option("--wait", o->wait, "s to listen for the services' heartbeats")->capture_default_str();
  set_action(*c, [o] { return run_status(*o); });
}

}  // namespace situated::tools
