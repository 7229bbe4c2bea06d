#include "status.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "health_board.hpp"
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
  bool follow = false;  // print each service as it is heard and each change of its state
  std::vector<std::string> services;  // only these (a container's health check names its own)
};

int run_status(const StatusOptions& o) {
  dds::Participant participant(o.domain);
  HealthBoard board(participant, o.ns);
  board.keep_only(o.services);
  const auto start = std::chrono::steady_clock::now();
  const auto until = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.wait));
  std::function<void(const HealthBoard::Entry&)> follow;
  if (o.follow)
    follow = [&](const HealthBoard::Entry& e) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("%6.1fs  %s %s pid %u on %s%s%s\n", t, e.service.c_str(), msgs::health::state_name(e.state),
                  e.pid, e.host.c_str(), e.detail.empty() ? "" : ": ", e.detail.c_str());
      std::fflush(stdout);
    };
  // Named services: done as soon as each is heard ready (a health check answers at once).
  while (std::chrono::steady_clock::now() < until && (o.services.empty() || o.follow || !board.all_ready(o.services)))
    board.pump(100, follow);
  if (board.empty()) {
    std::cout << "no service" << (o.services.empty() ? "" : " named") << " on domain " << o.domain
              << (o.ns.empty() ? "" : " namespace " + o.ns) << "\n";
    return kExitFailure;
  }
  board.print(stdout);
  if (!o.services.empty()) {
    const std::vector<std::string> missing = board.not_ready(o.services);
    for (const std::string& m : missing) std::cout << m << ": not ready\n";
    return missing.empty() ? 0 : 3;
  }
  return board.all_running_ready() ? 0 : 3;
}
}  // namespace

void add_status_command(CLI::App& app) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* c = app.add_subcommand("status", "one line per running service (from /health); exit 0 when all are ready");
  add_domain_option(*c, o->domain);
  c->add_option("--namespace", o->ns, "ROS namespace of the robot");
  c->add_option("--wait", o->wait, "s to listen for the services' heartbeats")->capture_default_str();
  c->add_option("--service", o->services,
                 "only this service (repeatable): exit 0 once each is heard ready, without waiting out --wait")
      ->check([](const std::string& name) -> std::string {
        const std::vector<std::string>& known = system_services();
        if (std::find(known.begin(), known.end(), name) != known.end()) return "";
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        return "'" + name + "' is not a service (" + list + ")";
      });
  c->add_flag("--follow", o->follow, "while listening, print a line as each service is heard and as its state changes");
  set_action(*c, [o] { return run_status(*o); });
}

}  // namespace situated::tools
