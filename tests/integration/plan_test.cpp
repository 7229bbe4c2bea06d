// Planning over loopback DDS (domain 48): the body's services, the encoder, the situator and
// the chaotic planner as processes; the test publishes a model and a goal. While the goal is
// active the robot stops after each event for the planner's answer; the plan's decisions are
// then executed at the following events, terminal points taking an entry too.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/rnn/model.hpp"
#include "support.hpp"

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace rnn = situated::rnn;
namespace topics = situated::msgs::topics;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;

TEST(ChaoticPlanner, PlansFromTheSituatedStateAndTheDetectorExecutesIt) {
  const int domain = 48;
  const std::string dom = std::to_string(domain);
  const auto out = out_dir("plan");
  dds::Participant p(domain);
  dds::Writer<msgs::Model> models(p, dds::ros_topic_name("", topics::kModel), topics::qos(topics::kModel, true));
  dds::Writer<msgs::Goal> goals(p, dds::ros_topic_name("", topics::kGoal), topics::qos(topics::kGoal, true));
  dds::QosProfile keep_all = topics::qos(topics::kBranchEvent, true);
  keep_all.depth = 0;
  dds::Reader<msgs::BranchEvent> events(p, dds::ros_topic_name("", topics::kBranchEvent), keep_all);
  dds::QosProfile plans_q = dds::QosProfile::reader_for(topics::qos(topics::kPlan, true));
  plans_q.depth = 256;
  dds::Reader<msgs::Plan> plans(p, dds::ros_topic_name("", topics::kPlan), plans_q);

  // A fixed random model of the paper's size, and a goal: the planner's job here is mechanics.
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 3);
  {
    msgs::Model m{};
    m.version = 1;
    m.p_dim = 5;
    m.c_dim = 4;
    m.hidden = 12;
    std::vector<double> params(model.params().data(), model.params().data() + model.params().size());
    msgs::borrow(m.params, params);
    std::string mode = "test";
    m.train_mode = mode.data();
    models.write(m);
  }
  std::vector<situated::launch::Process> procs;
  // Plan once (the paper's policy): the first program is executed whole, which is what is checked.
  procs.push_back(start_service("chaotic_planner", out, {"--domain", dom, "--lockstep", "--monitor", "false"}));
  procs.push_back(start_service("situator", out, {"--domain", dom, "--lockstep", "--threshold", "10"}));
  procs.push_back(start_service("kohonen_encoder", out, {"--domain", dom, "--lockstep", "--train_after", "10"}));
  procs.push_back(start_service("branch_detector", out, {"--domain", dom, "--lockstep", "--wait_event_subscribers", "2",
                                                        "--plan_wait", "30"}));  // sanitizer builds are slow
  procs.push_back(start_service("sensor_driver", out, {"--domain", dom, "--lockstep"}));
  procs.push_back(start_service("world_simulator", out, {"--domain", dom, "--lockstep", "--workspace", "paper-room"}));
  ASSERT_TRUE(goals.wait_for_matched(2, 20s)) << "planner and detector read /goal";

  std::map<uint32_t, msgs::BranchEvent> seen;  // seq -> event (kind, decision, source)
  std::vector<std::pair<uint32_t, std::vector<uint8_t>>> new_plans;
  int answers = 0;
  bool goal_sent = false;
  const auto until = std::chrono::steady_clock::now() + 90s;
  while (std::chrono::steady_clock::now() < until) {
    events.take_each([&](const msgs::BranchEvent& m) {
      msgs::BranchEvent e{};
      e.seq = m.seq;
      e.kind = m.kind;
      e.decision = m.decision;
      e.decision_source = m.decision_source;
      seen[m.seq] = e;
    });
    plans.take_each([&](const msgs::Plan& m) {
      ++answers;
      if (m.status == msgs::plan_status::kNew)
        new_plans.emplace_back(m.situation_seq, std::vector<uint8_t>(m.program._buffer, m.program._buffer + m.program._length));
    });
    if (!goal_sent && seen.size() >= 12) {  // the encoder has a codebook: the situator follows
      situated::launch::Process goal = situated::test::start_situated(
          out, "goal.txt", {"goal", "--domain", dom, "--id", "1", "--p", "0.1,0.9,0.5,0.3,0.9"});
      ASSERT_EQ(goal.wait(30s).value_or(-1), 0) << read_file(out / "goal.txt");
      goal_sent = true;
    }
    if (!new_plans.empty() && seen.size() > new_plans.front().first + new_plans.front().second.size() + 2) break;
    std::this_thread::sleep_for(10ms);
  }
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) EXPECT_EQ(it->stop(), 0) << it->name();
  ASSERT_FALSE(new_plans.empty()) << read_file(out / "chaotic_planner.log");
  EXPECT_GE(answers, 2) << "the planner answers every event while the goal is active";
  // The plan answering event n is executed from event n + 1 on: branches take its decisions
  // (source plan), terminal points take an entry and turn.
  const auto& [n, program] = new_plans.front();
  ASSERT_GE(program.size(), 1u);
  ASSERT_LE(program.size(), 15u);
  for (size_t k = 0; k < program.size(); ++k) {
    const auto it = seen.find(n + 1 + static_cast<uint32_t>(k));
    ASSERT_NE(it, seen.end()) << "event " << n + 1 + k;
    if (it->second.kind == msgs::branch_event::kTerminal) continue;
    EXPECT_EQ(it->second.decision_source, msgs::branch_event::kSourcePlan) << "event " << it->first;
    EXPECT_EQ(it->second.decision, program[k]) << "event " << it->first;
  }
  const std::string det = read_file(out / "branch_detector.log");
  EXPECT_NE(det.find("goal 1 active"), std::string::npos) << det;
  EXPECT_NE(read_file(out / "chaotic_planner.log").find("plan "), std::string::npos);
}
