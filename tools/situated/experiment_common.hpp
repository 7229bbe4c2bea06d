#pragma once
// What the experiments share: their own DDS domain, the services as child processes with one
// log each, and a check that none has died.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <string_view>

#include "situated/dds/qos.hpp"
#include "situated/graph/probe.hpp"
#include "situated/launch/process.hpp"
#include "situated/launch/restart.hpp"
#include "situated/situator/situator.hpp"

namespace situated::tools {

// The domain of an experiment: the one asked for, else one of its own from the PID (150-229),
// so that experiments and tests running side by side never meet.
// Skips domains where situated services run (domain_in_use).
int experiment_domain(int requested);

// True when a situated service runs on the domain: a participant other than the probe has a
// /health writer (every service has one, in any namespace). Readers such as `situated echo` or
// `situated status` do not count. 0.4 s when nothing else is on the domain, at most 2 s.
bool domain_in_use(int domain);

// Starts services with "--domain D [--lockstep]" and their logs in <out>/logs/<name>.log.
// Supervised (supervise()): a service that dies is started again after a backoff, and
// failure() reports it only when its restart budget is spent.
class ServiceSet {
 public:
  ServiceSet(const std::filesystem::path& out, int domain, bool lockstep);
  ~ServiceSet();
  ServiceSet(const ServiceSet&) = delete;
  ServiceSet& operator=(const ServiceSet&) = delete;
  void start(const std::string& name, const std::vector<std::string>& args);
  // Restart the services that die, each by `policy`; `log` hears of every death and restart.
  void supervise(const launch::RestartPolicy& policy, std::function<void(const std::string&)> log);
  // "" while all run (or wait for a restart); else which one exited and with what code.
  std::string failure();
  // A supervised service that runs but is silent (`why`): killed by its PID, so that failure()
  // restarts it. False if `pid` is not the running process of `name`.
  bool kill_hung(const std::string& name, pid_t pid, const std::string& why);
  const std::optional<launch::RestartPolicy>& policy() const { return policy_; }
  // Stops them in the reverse order of their start; returns true if all exited cleanly.
  bool stop();
  std::string log_dir() const { return log_dir_.string(); }
  // Each service's newest log line, a line each ("name: line").
  std::string last_log_lines() const;
  struct Member {
    std::string name;
    pid_t pid;          // -1 while it waits for a restart
    int restarts;
  };
  std::vector<Member> members();

 private:
  struct Supervised {
    launch::ProcessSpec spec;
    std::optional<launch::Process> proc;
    launch::RestartTracker tracker;
    double restart_at = -1.0;  // s on the steady clock, while it waits for a restart
  };
  static double now_s();
  std::filesystem::path log_dir_;
  std::vector<std::string> common_;
  std::vector<Supervised> procs_;
  std::optional<launch::RestartPolicy> policy_;
  std::function<void(const std::string&)> log_;
};

// The reader QoS of an experiment that records a registered topic: matches its writers, and
// keeps everything when the topic is reliable (in lock-step a slow recorder then slows the
// simulation down through flow control instead of losing samples).
dds::QosProfile recorder_qos(std::string_view topic, bool lockstep);

// Table 1 of the paper (one run per trial): samples, iterations, average steps to situate, MSPE.
struct PaperTrial {
  int samples, iterations;
  double steps, mspe;
};
inline constexpr PaperTrial kPaperTable1[] = {{49, 20000, 19.4, 0.131}, {102, 20000, 9.6, 0.072}, {193, 40000, 5.2, 0.009}};

// Parses "A..B" or "A" into the seeds A..B; throws std::invalid_argument naming the text.
std::vector<uint64_t> parse_seed_range(const std::string& text);

// The median of v (NaN when v is empty).
double median(std::vector<double> v);
// v with `digits` digits after the point ("-" when not finite), for the experiments' tables.
std::string fixed(double v, int digits);
// A result's number, NaN when it is null or not a number (fixed() then prints "-"); with a key,
// NaN also when the object has no such member.
double number_or_nan(const nlohmann::json& v);
double number_or_nan(const nlohmann::json& object, const char* key);

// One --set entry "service.param=value"; throws std::invalid_argument for another shape.
struct SetEntry {
  std::string service, name, value;
};
SetEntry parse_set_entry(const std::string& entry);

// A service's flags: the experiment's own ("--name", "value" pairs), each replaced by a --set
// entry for that service and parameter, then the other --set entries for that service.
std::vector<std::string> service_args(const std::vector<std::string>& sets, const std::string& service,
                                      const std::vector<std::string>& own);

// The simulator, profile and detector parameters the services of a run start with: their
// defaults with the run's --set entries for world_simulator, sensor_driver and branch_detector
// applied, so that the true graph is probed for the robot the run has. Bad entries throw
// service::ConfigError naming the entry.
graph::ChainConfig chain_config_from_sets(const std::vector<std::string>& sets);
// The situator's rule (threshold, successes, hypotheses) a run's situator starts with: its
// defaults with the run's --set entries for situator applied. Bad entries throw
// service::ConfigError naming the entry.
situator::SituatorConfig situator_config_from_sets(const std::vector<std::string>& sets);
// Whether `service` is one of the robot's body (world_simulator, sensor_driver, branch_detector):
// the services `experiment wander` runs and chain_config_from_sets reads.
bool is_body_service(const std::string& service);

// Parses "49,102,193" into sizes >= min; throws std::invalid_argument naming the option.
std::vector<uint32_t> parse_size_list(const std::string& text, const std::string& option, uint32_t min);

}  // namespace situated::tools
