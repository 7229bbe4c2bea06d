#include "situated/service/service.hpp"

#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "health.hpp"

namespace situated::service {

std::string Context::topic(std::string_view ros_name) const { return dds::ros_topic_name(ns, ros_name); }

void Context::wait_for_shutdown() const {
  dds::WaitSet ws(participant, &shutdown);
  while (ws.wait(std::chrono::seconds(1))) {}
}

void Context::ready(const std::string& detail) const {
  log->info("ready: {}", detail);
  if (health) health->set(msgs::health::kReady, detail);
}

void Context::waiting(const std::string& detail) const {
  log->info("waiting: {}", detail);
  if (health) health->set(msgs::health::kStarting, detail);
}

void Context::degraded(const std::string& detail) const {
  log->warn("degraded: {}", detail);
  if (health) health->set(msgs::health::kDegraded, detail);
}

namespace {
// Started by a situated launcher (SITUATED_PARENT_PID): SIGTERM when that parent dies, so that
// a crashed experiment or test leaves no service behind. Returns false if it has died already.
bool exit_with_parent() {
  const char* p = std::getenv("SITUATED_PARENT_PID");
  if (p == nullptr || *p == 0) return true;
  const long parent = std::atol(p);
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) return true;
  return getppid() == parent;
}

int default_domain() {
  const char* d = std::getenv("SITUATED_DOMAIN");
  return (d && *d) ? std::atoi(d) : 0;
}
}  // namespace

int run_service(int argc, char** argv, const ServiceSpec& spec) {
  // A file that reaches the size limit (ulimit -f) gives a write error the service reports,
  // rather than ending the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{spec.summary, spec.name};
  app.get_formatter()->column_width(42);
  std::string config_path;
  int domain = default_domain();
  std::string ns;
  bool lockstep = false;
  bool print_config = false;
  std::string log_level;
  app.add_option("--config", config_path, "YAML file of parameters (flags override it)");
  app.add_option("--domain", domain, "DDS domain id (env SITUATED_DOMAIN)")->capture_default_str();
  app.add_option("--namespace", ns, "ROS namespace of the robot, e.g. /robot1");
  app.add_flag("--lockstep", lockstep, "lock-step clock: reliable sensor streams, one step per command (env SITUATED_LOCKSTEP=1)")
      ->envname("SITUATED_LOCKSTEP");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error (env SPDLOG_LEVEL)");
  std::string security_dir;
  app.add_option("--security", security_dir,
                 "DDS Security: the directory of `situated security init`; the service authenticates as its own name "
                 "(env SITUATED_SECURITY)")
      ->envname("SITUATED_SECURITY");
  app.add_flag("--print-config", print_config, "print the effective parameters as YAML and exit");

  Params params;
  spec.declare(params);
  params.add_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (!config_path.empty()) params.load_yaml_file(config_path);
    params.apply_cli();
    if (spec.validate) spec.validate();
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": configuration error: " << e.what() << "\n";
    return 2;
  }
  if (print_config) {
    std::cout << params.to_yaml();
    return 0;
  }

  auto log = spdlog::stderr_color_mt(spec.name);
  spdlog::set_default_logger(log);
  spdlog::cfg::load_env_levels();
  if (!log_level.empty()) log->set_level(spdlog::level::from_str(log_level));

  if (!exit_with_parent()) {
    std::cerr << spec.name << ": the process that started it has gone\n";
    return 1;
  }
  try {
    // Signals are blocked before the DDS threads start, so that they inherit the mask.
    dds::ShutdownGuard shutdown;
    std::optional<dds::Security> security;
    if (!security_dir.empty()) security = dds::Security{security_dir, spec.name};
    dds::Participant participant(static_cast<dds_domainid_t>(domain), security);
    Health health(participant, spec.name, ns);
    Context ctx{spec.name, ns, lockstep, participant, shutdown, log, &health};
    log->info("starting on domain {} namespace '{}' ({} clock{})", domain, ns, lockstep ? "lock-step" : "real-time",
              security ? ", DDS Security as '" + spec.name + "'" : std::string());
    int rc = 1;
    try {
      rc = spec.run(ctx);
    } catch (...) {
      health.set(msgs::health::kStopped, "fatal error");
      throw;
    }
    health.set(msgs::health::kStopped, "exit " + std::to_string(rc));
    log->info("stopped (exit {})", rc);
    return rc;
  } catch (const std::exception& e) {
    log->critical("fatal: {}", e.what());
    return 1;
  }
}

}  // namespace situated::service
