// The Kohonen encoder over loopback DDS: the body's services wander in lock-step, the encoder
// collects profiles, trains its map, publishes the codebook transient-local and the sensory
// input of every event; restarted on the same state directory it keeps what it had. Domain 42.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "support.hpp"

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;
using situated::test::wait_for;

TEST(KohonenEncoder, TrainsPublishesAndEncodesEveryEvent) {
  const int domain = 42;
  const std::string dom = std::to_string(domain);
  const auto out = out_dir("encoder");
  const std::string state = (out / "state").string();
  dds::Participant p(domain);
  dds::QosProfile keep_all = topics::qos(topics::kSensoryInput, true);
  keep_all.depth = 0;
  dds::Reader<msgs::SensoryInput> inputs(p, dds::ros_topic_name("", topics::kSensoryInput), keep_all);

  std::vector<situated::launch::Process> procs;
  procs.push_back(start_service("kohonen_encoder", out, {"--domain", dom, "--lockstep", "--train_after", "30", "--state_dir", state}));
  procs.push_back(start_service("branch_detector", out, {"--domain", dom, "--lockstep", "--wait_event_subscribers", "1"}));
  procs.push_back(start_service("sensor_driver", out, {"--domain", dom, "--lockstep"}));
  procs.push_back(start_service("world_simulator", out, {"--domain", dom, "--lockstep", "--workspace", "paper-room"}));

  std::vector<std::pair<uint32_t, std::vector<float>>> got;
  uint32_t version = 0;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (got.size() < 50 && std::chrono::steady_clock::now() < until) {
    inputs.take_each([&](const msgs::SensoryInput& m) {
      got.emplace_back(m.seq, std::vector<float>(m.p._buffer, m.p._buffer + m.p._length));
      version = m.codebook_version;
    });
    std::this_thread::sleep_for(20ms);
  }
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) EXPECT_EQ(it->stop(), 0) << it->name();
  ASSERT_GE(got.size(), 50u) << read_file(out / "kohonen_encoder.log");
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].first, i) << "sensory inputs must follow the events in order";
    ASSERT_EQ(got[i].second.size(), 5u);
    for (float v : got[i].second) {
      EXPECT_GE(v, 0.1f - 1e-6f);
      EXPECT_LE(v, 0.9f + 1e-6f);
    }
  }
  EXPECT_EQ(version, 1u);
  const std::string log = read_file(out / "kohonen_encoder.log");
  EXPECT_NE(log.find("trained the 6^3 map on 30 profiles"), std::string::npos) << log;

  // Restarted on its state: the codebook and the profiles are still there, and a late joiner
  // receives the codebook (transient-local).
  {
    auto enc = start_service("kohonen_encoder", out / "restart", {"--domain", dom, "--state_dir", state});
    dds::Reader<msgs::Codebook> cb(p, dds::ros_topic_name("", topics::kCodebook),
                                   dds::QosProfile::reader_for(topics::qos(topics::kCodebook, false)));
    uint32_t cb_version = 0, dims = 0, side = 0;
    size_t weights = 0;
    const auto until2 = std::chrono::steady_clock::now() + 20s;
    while (cb_version == 0 && std::chrono::steady_clock::now() < until2) {
      cb.take_each([&](const msgs::Codebook& m) {
        cb_version = m.version;
        dims = m.dims;
        side = m.side;
        weights = m.weights._length;
      });
      std::this_thread::sleep_for(50ms);
    }
    EXPECT_EQ(enc.stop(), 0);
    EXPECT_EQ(cb_version, 1u);
    EXPECT_EQ(dims, 3u);
    EXPECT_EQ(side, 6u);
    EXPECT_EQ(weights, 216u * 24u);
    const std::string log2 = read_file(out / "restart" / "kohonen_encoder.log");
    EXPECT_NE(log2.find("codebook v1"), std::string::npos) << log2;
    EXPECT_EQ(log2.find(": 0 profiles"), std::string::npos) << log2;
  }
}

// The model trainer downstream of the encoder: it persists every sample, trains at the listed
// dataset sizes, publishes each model transient-local with a new version, and keeps its
// dataset across a restart. Domain 43.
TEST(ModelTrainer, TrainsAtTheListedSizesPublishesAndPersists) {
  const int domain = 43;
  const std::string dom = std::to_string(domain);
  const auto out = out_dir("trainer");
  const std::string state = (out / "state").string();
  std::vector<situated::launch::Process> procs;
  procs.push_back(start_service("model_trainer", out, {"--domain", dom, "--lockstep", "--train_at", "30,60", "--train.iterations",
                                                       "3000", "--state_dir", state}));
  procs.push_back(start_service("kohonen_encoder", out, {"--domain", dom, "--lockstep", "--train_after", "20"}));
  procs.push_back(start_service("branch_detector", out, {"--domain", dom, "--lockstep", "--wait_event_subscribers", "1"}));
  procs.push_back(start_service("sensor_driver", out, {"--domain", dom, "--lockstep"}));
  procs.push_back(start_service("world_simulator", out, {"--domain", dom, "--lockstep", "--workspace", "paper-room", "--max_sim_time", "900"}));
  dds::Participant p(domain);
  dds::Reader<msgs::Model> models(p, dds::ros_topic_name("", topics::kModel),
                                  dds::QosProfile::reader_for(topics::qos(topics::kModel, true)));
  uint32_t version = 0;
  size_t params = 0;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (version < 2 && std::chrono::steady_clock::now() < until) {
    models.take_each([&](const msgs::Model& m) {
      version = std::max(version, m.version);
      params = m.params._length;
    });
    std::this_thread::sleep_for(50ms);
  }
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) EXPECT_EQ(it->stop(), 0) << it->name();
  EXPECT_EQ(version, 2u) << read_file(out / "model_trainer.log");
  EXPECT_EQ(params, 12u * 10u + 12u + 9u * 12u + 9u);  // the 10-12-9 net
  const std::string trials = read_file(fs::path(state) / "trials.jsonl");
  EXPECT_NE(trials.find("\"samples\":30"), std::string::npos) << trials;
  EXPECT_NE(trials.find("\"samples\":60"), std::string::npos) << trials;

  auto again = start_service("model_trainer", out / "restart", {"--domain", dom, "--state_dir", state});
  // It reports the state it loaded once it has read it.
  const auto restarted = [&] { return read_file(out / "restart" / "model_trainer.log"); };
  EXPECT_TRUE(wait_for([&] { return restarted().find("state in") != std::string::npos; }, 30s)) << restarted();
  EXPECT_EQ(again.stop(), 0);
  const std::string log = restarted();
  EXPECT_NE(log.find("model v2"), std::string::npos) << log;
  EXPECT_EQ(log.find(": 0 samples"), std::string::npos) << log;
}

// The whole learning chain: once a model is out, the situator follows the robot, publishing for
// every sensory input its context, the prediction made one step earlier and the error of it.
// (Whether it becomes situated depends on the model's quality: that is measured by the learning
// experiment, not asserted here.) Domain 44.
TEST(Situator, FollowsTheRobotWithTheLatestModel) {
  const int domain = 44;
  const std::string dom = std::to_string(domain);
  const auto out = out_dir("situator");
  std::vector<situated::launch::Process> procs;
  procs.push_back(start_service("situator", out, {"--domain", dom, "--lockstep"}));
  procs.push_back(start_service("model_trainer", out, {"--domain", dom, "--lockstep", "--train_at", "60", "--train.iterations", "6000"}));
  procs.push_back(start_service("kohonen_encoder", out, {"--domain", dom, "--lockstep", "--train_after", "40"}));
  procs.push_back(start_service("branch_detector", out, {"--domain", dom, "--lockstep", "--wait_event_subscribers", "1"}));
  procs.push_back(start_service("sensor_driver", out, {"--domain", dom, "--lockstep"}));
  procs.push_back(start_service("world_simulator", out, {"--domain", dom, "--lockstep", "--workspace", "paper-room"}));
  dds::Participant p(domain);
  dds::Reader<msgs::Situation> sit(p, dds::ros_topic_name("", topics::kSituation),
                                   dds::QosProfile::reader_for(topics::qos(topics::kSituation, true)));
  int seen = 0, with_prediction = 0;
  uint32_t last_seq = 0, model_version = 0;
  const auto until = std::chrono::steady_clock::now() + 90s;
  while (seen < 20 && std::chrono::steady_clock::now() < until) {
    sit.take_each([&](const msgs::Situation& m) {
      EXPECT_EQ(m.context._length, 4u);
      ASSERT_EQ(m.p._length, 5u);
      if (seen > 0) {
        EXPECT_EQ(m.seq, last_seq + 1) << "one situation per sensory input, in order";
      }
      last_seq = m.seq;
      model_version = m.model_version;
      ++seen;
      if (m.predicted._length == 0) return;  // the first input after a model has no prediction yet
      ++with_prediction;
      ASSERT_EQ(m.predicted._length, 5u);
      ASSERT_EQ(m.error._length, 5u);
      for (uint32_t i = 0; i < 5; ++i)
        EXPECT_NEAR(m.error._buffer[i], std::abs(m.p._buffer[i] - m.predicted._buffer[i]), 1e-6);
    });
    std::this_thread::sleep_for(20ms);
  }
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) EXPECT_EQ(it->stop(), 0) << it->name();
  EXPECT_GE(seen, 20) << read_file(out / "situator.log");
  EXPECT_GE(with_prediction, 19);
  EXPECT_EQ(model_version, 1u);
}
