#pragma once
// The learning run shared by the experiments: every service of section 5.1 as a process, the
// trials of Table 1, and what the experiment reads from DDS as it arrives. experiment_learn.cpp
// runs it; experiment_plan.cpp runs it and then plans.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiment_common.hpp"
#include "experiment_learn.hpp"
#include "learn_eval.hpp"
#include "situated/dds/dds.hpp"
#include "situated/graph/graph.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {
class TruePoses;
}

namespace situated::tools::learn {

using learn_eval::Vec;
using namespace std::chrono_literals;

inline Vec to_vec(const dds_sequence_float& s) { return Vec(s._buffer, s._buffer + s._length); }

struct Input {
  uint32_t seq;
  int x;
  Vec p;
};
struct Sit {
  uint32_t seq, episode, model_version, steps;
  bool situated;
  bool replayed;  // situated again for a RESET at an input already passed (the robot met it once)
  Vec context, p, predicted, error;
};
struct ModelInfo {
  uint32_t version, samples, runs;
  uint64_t iterations;
  double mse, seconds;
  std::string mode;
};
struct Reply {
  uint32_t model_version, p_dim, steps;
  Vec predicted, contexts;
  std::string error;
};

// Everything the experiment reads, taken from DDS as it arrives.
class Observer {
 public:
  Observer(const dds::Participant& p, double deadline_s) : deadline_(std::chrono::steady_clock::now() +
                                                                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(deadline_s))),
                                                           waitset_(p) {
    namespace t = msgs::topics;
    auto keep_all = [](std::string_view topic) { return recorder_qos(topic, true); };
    inputs_in_.emplace(p, dds::ros_topic_name("", t::kSensoryInput), keep_all(t::kSensoryInput));
    sits_in_.emplace(p, dds::ros_topic_name("", t::kSituation), keep_all(t::kSituation));
    models_in_.emplace(p, dds::ros_topic_name("", t::kModel), dds::QosProfile::reader_for(t::qos(t::kModel, true)));
    replies_in_.emplace(p, dds::ros_topic_name("", t::kLookaheadReply), keep_all(t::kLookaheadReply));
    waitset_.attach(*inputs_in_);
    waitset_.attach(*sits_in_);
    waitset_.attach(*models_in_);
    waitset_.attach(*replies_in_);
  }

  // Takes what has arrived; throws on timeout or when a service died. After every minute in
  // which nothing arrived, a line on stderr says so with each service's last log line.
  void pump(ServiceSet& services) {
    waitset_.wait(50ms);
    size_t arrived = 0;
    arrived += inputs_in_->take_each([&](const msgs::SensoryInput& m) {
      index_[m.seq] = inputs.size();
      inputs.push_back({m.seq, m.decision, to_vec(m.p)});
    });
    arrived += sits_in_->take_each([&](const msgs::Situation& m) {
      sits.push_back({m.seq, m.episode, m.model_version, m.steps, m.situated, m.replayed, to_vec(m.context), to_vec(m.p),
                      to_vec(m.predicted), to_vec(m.error)});
    });
    arrived += models_in_->take_each([&](const msgs::Model& m) {
      models[m.request_id] = {m.version, m.samples, m.runs, m.iterations, m.mse_per_output_unit, m.train_seconds,
                              m.train_mode != nullptr ? m.train_mode : ""};
    });
    arrived += replies_in_->take_each([&](const msgs::LookaheadReply& m) {
      replies[m.id] = {m.model_version, m.p_dim, m.steps, to_vec(m.predicted), to_vec(m.contexts),
                       m.error != nullptr ? m.error : ""};
    });
    note_quiet(services, arrived > 0);
    if (on_pump) on_pump();
    if (const std::string f = services.failure(); !f.empty()) throw std::runtime_error(f);
    if (std::chrono::steady_clock::now() > deadline_) throw std::runtime_error("timeout");
  }

  // Every reader has met its writer (the encoder, the situator and the trainer listen and speak).
  bool wait_matched(std::chrono::milliseconds timeout) const {
    return inputs_in_->wait_for_matched(1, timeout) && sits_in_->wait_for_matched(1, timeout) &&
           models_in_->wait_for_matched(1, timeout) && replies_in_->wait_for_matched(1, timeout);
  }

  template <class Pred>
  void pump_until(ServiceSet& services, Pred done) {
    while (!done()) pump(services);
  }

  const Input* input(uint32_t seq) const {
    auto it = index_.find(seq);
    return it == index_.end() ? nullptr : &inputs[it->second];
  }
  // The newest model version heard of (0: none): the final trial's, once the trials are done.
  uint32_t newest_model() const {
    uint32_t v = 0;
    for (const auto& [request, m] : models) v = std::max(v, m.version);
    return v;
  }

  // deques: what run_test() points into stays where it is while more arrives
  std::deque<Input> inputs;
  std::deque<Sit> sits;
  std::map<uint32_t, ModelInfo> models;  // by request id
  std::map<uint32_t, Reply> replies;     // by request id
  std::map<uint32_t, graph::Pose> poses;  // true pose at each event, by seq, when known (evaluation only)
  std::function<void()> on_pump;         // called after every pump (other experiments' readers)

 private:
  void note_quiet(ServiceSet& services, bool arrived) {
    const auto now = std::chrono::steady_clock::now();
    if (arrived) quiet_since_ = now;
    if (now - quiet_since_ < kQuiet || now - noted_ < kQuiet) return;
    noted_ = now;
    std::cerr << "  waiting: no sensory input, situation, model or lookahead reply for "
              << std::chrono::duration_cast<std::chrono::seconds>(now - quiet_since_).count() << " s (" << inputs.size()
              << " inputs, " << sits.size() << " situations, " << models.size() << " models so far); their last lines:\n"
              << services.last_log_lines();
  }
  static constexpr std::chrono::seconds kQuiet{60};
  std::chrono::steady_clock::time_point quiet_since_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point noted_{};
  std::chrono::steady_clock::time_point deadline_;
  dds::WaitSet waitset_;
  std::optional<dds::Reader<msgs::SensoryInput>> inputs_in_;
  std::optional<dds::Reader<msgs::Situation>> sits_in_;
  std::optional<dds::Reader<msgs::Model>> models_in_;
  std::optional<dds::Reader<msgs::LookaheadReply>> replies_in_;
  std::map<uint32_t, size_t> index_;
};


// What another experiment adds to the learning run.
struct Hooks {
  std::function<void(ServiceSet&)> on_services;                      // before any service starts (supervise())
  std::vector<std::pair<std::string, std::vector<std::string>>> extra_services;  // started with the learning services
  std::function<void()> on_pump;                                     // after every Observer::pump
  TruePoses* truth = nullptr;  // the experiment's reader of the truth: run_seed pumps it (else its own)
  std::function<nlohmann::json(Observer&, ServiceSet&)> after_trials;  // its result goes to "after"
  // Once the learning services listen, just before the robot moves (its services start, or,
  // attached, the branch detector is let go by a last /branch_event reader).
  std::function<void()> before_robot;
  // Drive the services already running on the domain (`situated scenario`): none is started or
  // stopped and their state is left as it is; the ServiceSet given to the hooks is empty.
  bool attach = false;
};

// The sensory-motor sequence the robot lived, [{seq, x, p, pose}] (pose: the true {x, y, yaw} of
// the event, null when unknown; `situated goal --point` reads it).
nlohmann::json sequence_json(const Observer& obs);
// sequence.json: that sequence with what `situated goal --point` probes the true graph with (the
// workspace and the run's --set entries).
nlohmann::json sequence_document(nlohmann::json sequence, const std::string& ws_path, const std::vector<std::string>& sets);

// The services of a learning run and the parameters each is started with (besides --domain and
// --lockstep), in the order they start: the learning services, `extra`, then the robot's.
struct ServiceCommand {
  std::string name;
  std::vector<std::string> args;
};
std::vector<ServiceCommand> service_commands(const LearnOptions& o, uint64_t seed, const std::filesystem::path& dir,
                                             const std::string& ws_path,
                                             const std::vector<std::pair<std::string, std::vector<std::string>>>& extra);

// One seed of the protocol on `participant` (domain `domain`): services started (or, with
// hooks.attach, the running ones met), trials run, hooks called, services stopped. Throws
// std::runtime_error on timeout or a dead service.
nlohmann::json run_seed(const LearnOptions& o, uint64_t seed, const std::filesystem::path& dir, const std::string& ws_path,
                        dds::Participant& participant, int domain, const Hooks& hooks = {});

}  // namespace situated::tools::learn
