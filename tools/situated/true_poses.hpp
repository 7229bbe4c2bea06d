#pragma once
// What the experiments read of the truth while the robot runs: the true pose at each event
// (from /ground_truth, matched by stamp), the events themselves and the planner's answers.
// Evaluation only: nothing of it reaches a service.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiment_common.hpp"
#include "situated/dds/dds.hpp"
#include "situated/graph/graph.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

class TruePoses {
 public:
  // lockstep: the robot's clock (the ground truth is a sensor stream: reliable in lock-step
  // only). Without `now`, nothing is read until listen(): its /branch_event reader is what a
  // lock-step branch detector waiting for readers (wait_event_subscribers) counts.
  explicit TruePoses(const dds::Participant& p, bool lockstep = true, bool now = true) : participant_(&p), lockstep_(lockstep) {
    if (now) listen();
  }
  void listen() {
    if (gt_) return;
    namespace t = msgs::topics;
    gt_.emplace(*participant_, dds::ros_topic_name("", t::kGroundTruth), recorder_qos(t::kGroundTruth, lockstep_));
    ev_.emplace(*participant_, dds::ros_topic_name("", t::kBranchEvent), recorder_qos(t::kBranchEvent, lockstep_));
    plans_.emplace(*participant_, dds::ros_topic_name("", t::kPlan), recorder_qos(t::kPlan, lockstep_));
  }
  void pump() {
    if (!gt_) return;
    gt_->take_each([&](const msgs::Odometry& m) {
      const double yaw = msgs::yaw_of(m.pose.pose.orientation);
      recent_.push_back({msgs::from_stamp(m.header.stamp), {m.pose.pose.position.x, m.pose.pose.position.y, yaw}});
      ++scans_seen_;
      while (recent_.size() > kKeep) recent_.pop_front();
    });
    ev_->take_each([&](const msgs::BranchEvent& m) {
      events[m.seq] = Event{m.seq, m.kind, m.decision, m.decision_source, m.travel_distance, std::nullopt, m.awaiting_plan};
      pending_.push_back({m.seq, msgs::from_stamp(m.header.stamp)});
    });
    // An event's pose is the ground truth of its scan, which may arrive after the event: events
    // wait for it while that scan could still come (the oldest are given up beyond kKeep).
    std::erase_if(pending_, [&](const std::pair<uint32_t, double>& ev) {
      for (auto it = recent_.rbegin(); it != recent_.rend() && it->first > ev.second - kSameStamp; ++it)  // newest first
        if (std::abs(it->first - ev.second) < kSameStamp) {
          events[ev.first].pose = it->second;
          resolved_.push_back({ev.first, it->second});
          return true;
        }
      return false;
    });
    while (pending_.size() > kKeepPending) pending_.erase(pending_.begin());
    plans_->take_each([&](const msgs::Plan& m) {
      PlanMsg p{m.id, m.status, m.goal_id, m.situation_seq, std::string(m.program._buffer, m.program._buffer + m.program._length),
                m.plan_ms, m.cost, m.cost_goal, std::vector<float>(m.predicted._buffer, m.predicted._buffer + m.predicted._length),
                {}, {}};
      for (char& c : p.program) c = c ? '1' : '0';
      // The other distinct programs the search found, concatenated in the message.
      uint32_t at = 0;
      for (uint32_t k = 0; k < m.alternative_lengths._length; ++k) {
        const uint32_t len = m.alternative_lengths._buffer[k];
        if (at + len > m.alternatives._length) break;  // a malformed message: keep what fits
        std::string a;
        for (uint32_t i = at; i < at + len; ++i) a += m.alternatives._buffer[i] ? '1' : '0';
        p.alternatives.push_back(a);
        p.alternative_costs.push_back(k < m.alternative_costs._length ? m.alternative_costs._buffer[k] : NAN);
        at += len;
      }
      plans.push_back(p);
    });
  }
  struct Event {
    uint32_t seq;
    uint8_t kind, decision, source;
    float distance;
    std::optional<graph::Pose> pose;
    bool awaiting = false;  // the robot stopped after it for a plan
  };
  struct PlanMsg {
    uint32_t id;
    uint8_t status;
    uint32_t goal_id, situation_seq;
    std::string program;
    double plan_ms, cost;
    double cost_goal;                        // E_g of the program
    std::vector<float> predicted;            // tau x P, step-major: p-hat at the events n+2 .. n+1+tau
    std::vector<std::string> alternatives;  // other distinct programs found, least cost first
    std::vector<double> alternative_costs;
  };
  // The events whose true pose became known since the last call, in that order.
  std::vector<std::pair<uint32_t, graph::Pose>> take_resolved() { return std::exchange(resolved_, {}); }
  // The latest true pose (none before the first /ground_truth).
  std::optional<graph::Pose> latest() const {
    return recent_.empty() ? std::nullopt : std::optional<graph::Pose>(recent_.back().second);
  }
  // How many scans of ground truth have been taken: the simulator's steps, as far as heard.
  uint64_t scans_seen() const { return scans_seen_; }
  std::map<uint32_t, Event> events;
  std::deque<PlanMsg> plans;  // a deque: what points into it stays valid while more arrive

 private:
  static constexpr size_t kKeep = 20000;  // scans of ground truth kept to match events with
  static constexpr size_t kKeepPending = 64;  // events waiting for their scan's ground truth
  static constexpr double kSameStamp = 1e-6;  // s: an event carries its scan's stamp exactly
  const dds::Participant* participant_;
  bool lockstep_;
  std::optional<dds::Reader<msgs::Odometry>> gt_;
  std::optional<dds::Reader<msgs::BranchEvent>> ev_;
  std::optional<dds::Reader<msgs::Plan>> plans_;
  std::deque<std::pair<double, graph::Pose>> recent_;
  std::vector<std::pair<uint32_t, double>> pending_;  // (seq, stamp) of events without a pose yet
  std::vector<std::pair<uint32_t, graph::Pose>> resolved_;
  uint64_t scans_seen_ = 0;
};

}  // namespace situated::tools
