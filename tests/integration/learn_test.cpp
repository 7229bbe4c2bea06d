// The learning protocol over loopback DDS: `situated experiment learn` with every service as a
// process (domain 45), and the situator's lookahead service on its own (domain 46).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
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
namespace fs = std::filesystem;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;

TEST(LearnExperiment, RunsTheProtocolWithEveryServiceOverDds) {
  const auto out = out_dir("learn");
  situated::launch::Process p = situated::test::start_situated(
      out, "situated.log",
      {"experiment", "learn", "--workspace", "t-maze", "--seed", "2", "--trials", "30,60", "--tests", "3",
       "--iterations", "3000", "--domain", "45", "--out", out.string(), "--no-plot", "--timeout", "240",
       "--set", "model_trainer.train.mode=warmup_closed_loop"});
  const std::optional<int> rc = p.wait(300s);
  ASSERT_TRUE(rc.has_value()) << "timed out";
  ASSERT_EQ(*rc, 0) << read_file(out / "situated.log");
  std::ifstream in(out / "learning.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["services_stopped_cleanly"].get<bool>());
  ASSERT_EQ(j["trials"].size(), 2u);
  EXPECT_GE(j["sequence"].size(), 60u);
  const int sizes[] = {30, 60};
  for (size_t k = 0; k < 2; ++k) {
    const nlohmann::json& t = j["trials"][k];
    EXPECT_EQ(t["samples"], sizes[k]);
    EXPECT_EQ(t["train_mode"], "warmup_closed_loop") << "--set reached the trainer";
    EXPECT_GE(t["iterations"].get<int>(), 3000);
    EXPECT_EQ(t["restarts"].get<int>(), t["runs"].get<int>() - 1);
    EXPECT_EQ(t["model_version"], k + 1);
    ASSERT_EQ(t["test_travels"].size(), 3u);
    int situated = 0;
    for (const nlohmann::json& tr : t["test_travels"]) {
      EXPECT_GE(tr["steps"].get<int>(), 3) << "two checked predictions need three inputs";
      if (!tr["situated"].get<bool>()) continue;
      ++situated;
      ASSERT_EQ(tr["predicted"].size(), 7u);
      ASSERT_EQ(tr["actual"].size(), 7u);
      ASSERT_EQ(tr["program"].size(), 7u);
      ASSERT_EQ(tr["contexts"].size(), 7u);
      EXPECT_EQ(tr["predicted"][0].size(), 5u);
      double sq = 0.0;
      for (size_t s = 0; s < 7; ++s)
        for (size_t u = 0; u < 5; ++u) {
          const double d = tr["predicted"][s][u].get<double>() - tr["actual"][s][u].get<double>();
          sq += d * d;
        }
      EXPECT_NEAR(tr["mspe"].get<double>(), sq / 35.0, 1e-4) << "MSPE is the mean over steps and units";
    }
    EXPECT_EQ(t["situated_tests"], situated);
    if (situated > 0) {
      EXPECT_TRUE(std::isfinite(t["mspe"].get<double>()));
      EXPECT_GT(t["mspe_mean_baseline"].get<double>(), 0.0);
    }
    // The test travels follow one another from the first input after the training set.
    uint32_t next = j["sequence"][sizes[k] - 1]["seq"].get<uint32_t>() + 1;
    for (const nlohmann::json& tr : t["test_travels"]) {
      EXPECT_EQ(tr["start_seq"].get<uint32_t>(), next);
      next = tr["end_seq"].get<uint32_t>() + 1;
    }
  }

  // The same Table 1 offline, from the recorded sequence: the same models (a seeded training on
  // the same samples) on the same travels give the same numbers, whatever the robot met while
  // the services trained and situated.
  situated::launch::Process r = situated::test::start_situated(
      out, "retrain.log",
      {"experiment", "retrain", "--from", out.string(), "--samples", "30,60", "--tests", "3", "--iterations", "3000",
       "--out", (out / "retrain").string(), "--no-plot", "--set", "model_trainer.train.mode=warmup_closed_loop"});
  const std::optional<int> rrc = r.wait(200s);
  ASSERT_TRUE(rrc.has_value()) << "retrain timed out";
  ASSERT_EQ(*rrc, 0) << read_file(out / "retrain.log");
  std::ifstream rin(out / "retrain" / "retrain.json");
  const nlohmann::json offline = nlohmann::json::parse(rin)["runs"][0]["trials"];
  ASSERT_EQ(offline.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const nlohmann::json& live = j["trials"][k];
    const nlohmann::json& off = offline[k];
    EXPECT_NEAR(off["mse_per_output_unit"].get<double>(), live["mse_per_output_unit"].get<double>(), 1e-9)
        << "trial " << k + 1 << ": the trainer and the offline training made different models";
    ASSERT_EQ(off["test_travels"].size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const nlohmann::json& a = live["test_travels"][i];
      const nlohmann::json& b = off["test_travels"][i];
      EXPECT_EQ(a["start_seq"].get<size_t>(), b["start"].get<size_t>()) << "trial " << k + 1 << " travel " << i;
      EXPECT_EQ(a["situated"], b["situated"]) << "trial " << k + 1 << " travel " << i;
      EXPECT_EQ(a["steps"], b["steps"]) << "trial " << k + 1 << " travel " << i;
      if (a["situated"].get<bool>() && b["situated"].get<bool>()) {
        EXPECT_NEAR(a["mspe"].get<double>(), b["mspe"].get<double>(), 1e-5) << "trial " << k + 1 << " travel " << i;
      }
    }
  }
}

namespace {
// A model of the paper's size with fixed random weights, as the trainer would publish it.
void publish_model(dds::Writer<msgs::Model>& w, const rnn::ForwardModel& model, uint32_t version, size_t drop = 0) {
  msgs::Model m{};
  m.version = version;
  m.p_dim = 5;
  m.c_dim = 4;
  m.hidden = 12;
  std::vector<double> params(model.params().data(), model.params().data() + model.params().size() - drop);
  msgs::borrow(m.params, params);
  std::string mode = "test";
  m.train_mode = mode.data();
  w.write(m);
}
}  // namespace

TEST(Situator, LookaheadServiceAnswersAndRefusesBadRequests) {
  const int domain = 46;
  const auto out = out_dir("lookahead");
  auto sit = start_service("situator", out, {"--domain", std::to_string(domain)});
  dds::Participant p(domain);
  dds::Writer<msgs::Model> models(p, dds::ros_topic_name("", topics::kModel), topics::qos(topics::kModel, false));
  dds::Writer<msgs::LookaheadRequest> req(p, dds::ros_topic_name("", topics::kLookaheadRequest),
                                          topics::qos(topics::kLookaheadRequest, false));
  dds::Reader<msgs::LookaheadReply> rep(p, dds::ros_topic_name("", topics::kLookaheadReply),
                                        dds::QosProfile::reader_for(topics::qos(topics::kLookaheadReply, false)));
  ASSERT_TRUE(req.wait_for_matched(1, 20s));
  ASSERT_TRUE(rep.wait_for_matched(1, 20s));
  ASSERT_TRUE(models.wait_for_matched(1, 20s));
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 7);
  publish_model(models, model, 3, 1);  // one weight short: dropped
  // (latched, depth 1: the next model would replace it before delivery, so wait for the verdict)
  for (int i = 0; i < 200 && read_file(out / "situator.log").find("dropped a model") == std::string::npos; ++i)
    std::this_thread::sleep_for(50ms);
  publish_model(models, model, 4);

  auto ask = [&](uint32_t id, std::vector<float> c, std::vector<float> p0, std::vector<uint8_t> program) {
    msgs::LookaheadRequest r{};
    r.id = id;
    msgs::borrow(r.context, c);
    msgs::borrow(r.p0, p0);
    msgs::borrow(r.program, program);
    req.write(r);
    std::optional<std::pair<std::string, std::vector<float>>> got;
    uint32_t version = 0;
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (!got && std::chrono::steady_clock::now() < until) {
      rep.take_each([&](const msgs::LookaheadReply& m) {
        if (m.id != id) return;
        version = m.model_version;
        got.emplace(m.error != nullptr ? m.error : "", std::vector<float>(m.predicted._buffer, m.predicted._buffer + m.predicted._length));
      });
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_TRUE(got.has_value()) << "no reply to request " << id;
    if (got && got->first.empty()) {
      EXPECT_EQ(version, 4u);
    }
    return got.value_or(std::make_pair(std::string("no reply"), std::vector<float>{}));
  };
  const std::vector<float> c0{0.2f, 0.4f, 0.6f, 0.8f}, p0{0.1f, 0.5f, 0.9f, 0.3f, 0.1f};
  // The model may arrive after the first request: ask until it has one.
  std::pair<std::string, std::vector<float>> ok;
  for (uint32_t id = 1; id < 50; ++id) {
    ok = ask(id, c0, p0, {1, 0, 1});
    if (ok.first.find("no model") == std::string::npos) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(ok.first, "");
  ASSERT_EQ(ok.second.size(), 15u);
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXf>(c0.data(), 4).cast<double>();
  const Eigen::VectorXd pp = Eigen::Map<const Eigen::VectorXf>(p0.data(), 5).cast<double>();
  const Eigen::VectorXd x = (Eigen::VectorXd(3) << 1, 0, 1).finished();
  const rnn::Rollout expect = rnn::lookahead(model, pp, c, x);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(ok.second[static_cast<size_t>(5 * k + i)], expect.p(i, k), 1e-5);

  const float nan = std::nanf("");
  EXPECT_NE(ask(100, {0.1f, nan, 0.1f, 0.1f}, p0, {1}).first.find("context"), std::string::npos);
  EXPECT_NE(ask(101, c0, {0.1f, 0.1f}, {1}).first.find("p0"), std::string::npos);
  EXPECT_NE(ask(102, c0, p0, {0, 2}).first.find("program[1]"), std::string::npos);
  EXPECT_NE(ask(103, c0, p0, {}).first.find("program"), std::string::npos);
  EXPECT_EQ(sit.stop(), 0);
  const std::string log = read_file(out / "situator.log");
  EXPECT_NE(log.find("dropped a model"), std::string::npos) << log;
  EXPECT_NE(log.find("refused lookahead request 100"), std::string::npos) << log;
}
