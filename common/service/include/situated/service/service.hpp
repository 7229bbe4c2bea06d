#pragma once
// The one service skeleton: every service's main() is a few lines over run_service().
// It parses the common options (--config, --domain, --namespace, --lockstep, --log-level,
// --print-config) and the service's declared parameters, sets up the named spdlog logger, the
// shutdown guard (SIGINT/SIGTERM) and the DDS participant on the loopback configuration, then
// calls the service's run function.
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "situated/dds/dds.hpp"
#include "situated/service/params.hpp"

namespace spdlog { class logger; }

namespace situated::service {

class Health;  // the /health publisher of the skeleton (src/health.hpp)

struct Context {
  std::string name;                       // service name, also the logger's name
  std::string ns;                         // ROS namespace selecting the robot ("" or "/robot1")
  bool lockstep = false;                  // lock-step clock (reliable sensor QoS)
  dds::Participant& participant;
  dds::ShutdownGuard& shutdown;
  std::shared_ptr<spdlog::logger> log;
  // DDS topic name of a ROS topic in this service's namespace: "/scan" -> "rt/<ns>/scan".
  std::string topic(std::string_view ros_name) const;
  // Blocks until SIGINT/SIGTERM: for services that do all their work in DDS callbacks.
  void wait_for_shutdown() const;
  // Health on /health (and the log): the service is doing its job / something is wrong. The
  // skeleton publishes "starting" before run() and "stopped" after it, and a heartbeat.
  void ready(const std::string& detail) const;
  // Still starting, and why: e.g. a lock-step service waiting for its peers before it starts.
  void waiting(const std::string& detail) const;
  void degraded(const std::string& detail) const;
  Health* health = nullptr;
};

struct ServiceSpec {
  std::string name;                                 // e.g. "sensor_driver"
  std::string summary;                              // one line for --help
  std::function<void(Params&)> declare;             // declares the parameters
  std::function<void()> validate;                   // throws on bad values (after config + flags)
  std::function<int(Context&)> run;                 // the service loop; returns the exit code
};

int run_service(int argc, char** argv, const ServiceSpec& spec);

}  // namespace situated::service
