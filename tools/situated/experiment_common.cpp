#include "experiment_common.hpp"

#include <nlohmann/json.hpp>

#include "situated/branch_detector/node.hpp"
#include "situated/sensor_driver/node.hpp"
#include "situated/service/params.hpp"
#include "situated/situator/node.hpp"
#include "situated/world_simulator/node.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/msgs/topics.hpp"
#include <stdexcept>
#include <string_view>

namespace situated::tools {

namespace fs = std::filesystem;

bool domain_in_use(int domain) {
  // Peers on loopback announce themselves within milliseconds: no other participant after
  // kQuiet means no service. Another participant may be a reader only (`situated echo`,
  // `status`, a recorder); its writers follow its announcement, so they are looked at for up to
  // kListen before it is taken for one.
  constexpr auto kQuiet = std::chrono::milliseconds(400);
  constexpr auto kListen = std::chrono::milliseconds(2000);
  const std::string_view health_type = msgs::topics::get(msgs::topics::kHealth).type_name;
  dds::Participant probe(static_cast<dds_domainid_t>(domain));
  dds_guid_t own;
  if (dds_get_guid(probe.handle(), &own) != DDS_RETCODE_OK) return false;
  const dds_entity_t participants = dds_create_reader(probe.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  const dds_entity_t writers = dds_create_reader(probe.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (participants < 0 || writers < 0) return false;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < kListen) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    void* samples[64] = {};
    dds_sample_info_t infos[64];
    int n = dds_read(writers, samples, infos, 64, 64);
    bool service = false;
    for (int i = 0; i < n; ++i) {
      const auto* w = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      service = service || (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE && w->type_name != nullptr &&
                            health_type == w->type_name && std::memcmp(&own, &w->participant_key, sizeof own) != 0);
    }
    if (n > 0) dds_return_loan(writers, samples, n);
    if (service) return true;
    n = dds_read(participants, samples, infos, 64, 64);
    int others = 0;
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE && std::memcmp(&own, &p->key, sizeof own) != 0)
        ++others;
    }
    if (n > 0) dds_return_loan(participants, samples, n);
    if (others == 0 && std::chrono::steady_clock::now() - start >= kQuiet) return false;
  }
  return false;
}

int experiment_domain(int requested) {
  constexpr int kFirst = 150, kCount = 80;  // domains 150-229: clear of the tests (10-49)
  if (requested >= 0) return requested;
  // Experiments run side by side: start from one derived from the PID, skip the busy ones.
  const int start = static_cast<int>(getpid() % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int d = kFirst + (start + i) % kCount;
    if (!domain_in_use(d)) return d;
  }
  throw std::runtime_error("no free DDS domain in 150-229");
}

ServiceSet::ServiceSet(const fs::path& out, int domain, bool lockstep) : log_dir_(out / "logs") {
  common_ = {"--domain", std::to_string(domain)};
  if (lockstep) common_.push_back("--lockstep");
}

ServiceSet::~ServiceSet() { stop(); }

double ServiceSet::now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ServiceSet::start(const std::string& name, const std::vector<std::string>& args) {
  fs::create_directories(log_dir_);  // with the first service: a set that starts none leaves no logs/
  std::vector<std::string> all = common_;
  all.insert(all.end(), args.begin(), args.end());
  launch::ProcessSpec spec = launch::service_spec(name, std::move(all), log_dir_.string());
  spec.own_process_group = policy_.has_value();  // supervised: Ctrl-C reaches the supervisor only
  Supervised s{spec, std::nullopt, launch::RestartTracker(policy_.value_or(launch::default_restart_policy())), -1.0};
  s.proc.emplace(spec);
  s.tracker.started(now_s());
  procs_.push_back(std::move(s));
}

void ServiceSet::supervise(const launch::RestartPolicy& policy, std::function<void(const std::string&)> log) {
  launch::validate(policy);
  policy_ = policy;
  log_ = std::move(log);
  for (Supervised& s : procs_) s.tracker = launch::RestartTracker(policy);
}

std::string ServiceSet::failure() {
  for (Supervised& s : procs_) {
    if (s.proc && s.proc->running()) continue;
    const double now = now_s();
    if (s.proc) {
      const std::string why = s.spec.name + " exited with code " + std::to_string(s.proc->exit_code().value_or(-1));
      if (!policy_) return why;
      s.restart_at = s.tracker.died(now);
      s.proc.reset();
      if (s.restart_at < 0.0) return why + " (gave up after " + std::to_string(s.tracker.restarts_in_a_row()) + " restarts)";
      if (log_) log_(why + "; restarting in " + std::to_string(s.restart_at - now).substr(0, 4) + " s (restart " +
                     std::to_string(s.tracker.restarts()) + ", log " + s.spec.log_file + ")");
    }
    if (now >= s.restart_at) {
      s.proc.emplace(s.spec);
      s.tracker.started(now);
      s.restart_at = -1.0;
      if (log_) log_(s.spec.name + " restarted, pid " + std::to_string(s.proc->pid()));
    }
  }
  return "";
}

bool ServiceSet::kill_hung(const std::string& name, pid_t pid, const std::string& why) {
  for (Supervised& s : procs_) {
    if (s.spec.name != name || !s.proc || s.proc->pid() != pid || !s.proc->running()) continue;
    if (::kill(pid, SIGKILL) != 0) return false;
    s.proc->wait(std::chrono::seconds(2));  // reaped: the next failure() restarts it, once
    if (log_) log_(name + " hung (" + why + "): killed, pid " + std::to_string(pid));
    return true;
  }
  return false;
}

bool ServiceSet::stop() {
  bool clean = true;
  for (auto it = procs_.rbegin(); it != procs_.rend(); ++it)
    if (it->proc) clean = it->proc->stop() == 0 && clean;
  procs_.clear();
  return clean;
}

std::string ServiceSet::last_log_lines() const {
  std::string out;
  for (const Supervised& s : procs_) {
    std::ifstream in(s.spec.log_file);
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    out += "    " + s.spec.name + ": " + (last.empty() ? "(nothing logged)" : last) + "\n";
  }
  return out;
}

std::vector<ServiceSet::Member> ServiceSet::members() {
  std::vector<Member> out;
  for (Supervised& s : procs_) out.push_back({s.spec.name, s.proc ? s.proc->pid() : -1, s.tracker.restarts()});
  return out;
}

dds::QosProfile recorder_qos(std::string_view topic, bool lockstep) {
  dds::QosProfile q = dds::QosProfile::reader_for(msgs::topics::qos(topic, lockstep));
  if (q.reliability == dds::Reliability::Reliable) q.depth = 0;
  return q;
}

namespace {
uint64_t parse_u64(const std::string& s, const std::string& what) {
  size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || s[0] == '-') throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}
}  // namespace

std::vector<uint64_t> parse_seed_range(const std::string& text) {
  const size_t dots = text.find("..");
  const uint64_t a = parse_u64(text.substr(0, dots), "--seeds");
  const uint64_t b = dots == std::string::npos ? a : parse_u64(text.substr(dots + 2), "--seeds");
  if (b < a) throw std::invalid_argument("--seeds: '" + text + "' ends before it starts");
  std::vector<uint64_t> out;
  for (uint64_t s = a; s <= b; ++s) out.push_back(s);
  return out;
}

std::vector<uint32_t> parse_size_list(const std::string& text, const std::string& option, uint32_t min) {
  std::vector<uint32_t> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const uint64_t v = parse_u64(part, option);
    if (v < min || v > 1000000) throw std::invalid_argument(option + ": " + part + " is out of range");
    if (!out.empty() && v <= out.back()) throw std::invalid_argument(option + ": sizes must increase");
    out.push_back(static_cast<uint32_t>(v));
  }
  if (out.empty()) throw std::invalid_argument(option + ": no sizes in '" + text + "'");
  return out;
}

SetEntry parse_set_entry(const std::string& entry) {
  const size_t dot = entry.find('.'), eq = entry.find('=');
  if (dot == std::string::npos || eq == std::string::npos || eq < dot)
    throw std::invalid_argument("--set: '" + entry + "' is not service.param=value");
  return {entry.substr(0, dot), entry.substr(dot + 1, eq - dot - 1), entry.substr(eq + 1)};
}

std::vector<std::string> service_args(const std::vector<std::string>& sets, const std::string& service,
                                      const std::vector<std::string>& own) {
  std::vector<std::pair<std::string, std::string>> flags;
  for (size_t i = 0; i + 1 < own.size(); i += 2) flags.emplace_back(own[i], own[i + 1]);
  for (const std::string& s : sets) {
    const SetEntry e = parse_set_entry(s);
    if (e.service != service) continue;
    const std::string name = "--" + e.name;
    auto it = std::find_if(flags.begin(), flags.end(), [&](const auto& f) { return f.first == name; });
    if (it != flags.end()) it->second = e.value;
    else flags.emplace_back(name, e.value);
  }
  std::vector<std::string> out;
  for (const auto& [name, value] : flags) {
    out.push_back(name);
    out.push_back(value);
  }
  return out;
}

bool is_body_service(const std::string& service) {
  return service == "world_simulator" || service == "sensor_driver" || service == "branch_detector";
}

graph::ChainConfig chain_config_from_sets(const std::vector<std::string>& sets) {
  world_simulator::NodeConfig sim = world_simulator::default_node_config();
  sensor_driver::NodeConfig profile = sensor_driver::default_node_config();
  branch_detector::NodeConfig detector = branch_detector::default_node_config();
  service::Params sim_params, profile_params, detector_params;
  world_simulator::declare(sim_params, sim);
  sensor_driver::declare(profile_params, profile);
  branch_detector::declare(detector_params, detector);
  for (const std::string& s : sets) {
    const SetEntry e = parse_set_entry(s);
    const std::string where = "--set " + s;
    if (e.service == "world_simulator") sim_params.set(e.name, e.value, where);
    else if (e.service == "sensor_driver") profile_params.set(e.name, e.value, where);
    else if (e.service == "branch_detector") detector_params.set(e.name, e.value, where);
  }
  graph::ChainConfig c = graph::default_chain_config();
  c.sim = sim.sim;
  c.profile = profile.profile;
  c.detector = detector.detector;
  return c;
}

situator::SituatorConfig situator_config_from_sets(const std::vector<std::string>& sets) {
  situator::NodeConfig cfg = situator::default_node_config();
  service::Params params;
  situator::declare(params, cfg);
  for (const std::string& s : sets) {
    const SetEntry e = parse_set_entry(s);
    if (e.service == "situator") params.set(e.name, e.value, "--set " + s);
  }
  situator::validate(cfg.situator);
  return cfg.situator;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double number_or_nan(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }
double number_or_nan(const nlohmann::json& object, const char* key) {
  return object.contains(key) ? number_or_nan(object[key]) : NAN;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace situated::tools
