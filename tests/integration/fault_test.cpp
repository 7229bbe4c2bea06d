// Faults: a service killed in the middle of its work finishes it once restarted, and does not
// do it twice (DDS domain 87).
#include <gtest/gtest.h>
#include <signal.h>

#include <random>

#include "situated/dds/dds.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/model_trainer/dataset_io.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/rnn/model.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
namespace mt = situated::model_trainer;
using namespace std::chrono_literals;
using namespace situated;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;
using situated::test::wait_for;

namespace {

constexpr int kDomain = 87;
constexpr uint32_t kSamples = 60;

// A dataset of kSamples random samples, as the trainer would have kept them.
void write_dataset(const fs::path& state) {
  fs::create_directories(state);
  const auto p_dim = static_cast<uint32_t>(rnn::sizes_defaults().p);
  mt::DatasetWriter writer((state / "dataset.rec").string(), p_dim);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (uint32_t k = 0; k < kSamples; ++k) {
    mt::SampleRecord s;
    s.seq = k;
    s.stamp = 0.1 * k;
    for (uint32_t i = 0; i < p_dim; ++i) s.p.push_back(unit(rng));
    s.x = static_cast<uint8_t>(rng() % 2);
    writer.append(s);
  }
}

bool log_has(const fs::path& log, const std::string& text) { return read_file(log).find(text) != std::string::npos; }

TEST(TrainerRestart, ARequestInFlightIsAnsweredByTheRestartedTrainerAndOnlyOnce) {
  const fs::path out = out_dir("fault_trainer_restart");
  const fs::path state = out / "state";
  write_dataset(state);
  const std::vector<std::string> args{"--domain", std::to_string(kDomain), "--state_dir", state.string(),
                                      "--train_at", "", "--train.iterations", "150000", "--max_runs", "1",
                                      "--train.seed", "3"};
  dds::Participant participant(kDomain);
  namespace t = msgs::topics;
  dds::Writer<msgs::TrainRequest> requests(participant, dds::ros_topic_name("", t::kTrainRequest),
                                           t::qos(t::kTrainRequest, false));
  dds::Reader<msgs::Model> models(participant, dds::ros_topic_name("", t::kModel),
                                  dds::QosProfile::reader_for(t::qos(t::kModel, false)));

  // 1. The request is sent; the trainer is killed once it trains.
  {
    fs::create_directories(out / "first");
    auto first = start_service("model_trainer", out / "first", args);
    ASSERT_TRUE(requests.wait_for_matched(1, 20s)) << read_file(out / "first" / "model_trainer.log");
    msgs::TrainRequest req{};
    req.id = 1;
    req.samples = kSamples;
    requests.write(req);
    const fs::path log = out / "first" / "model_trainer.log";
    ASSERT_TRUE(wait_for([&] { return log_has(log, "training on 60 samples"); }, 60s, 5ms)) << read_file(log);
    ASSERT_EQ(kill(first.pid(), SIGKILL), 0);
    ASSERT_TRUE(first.wait(10s).has_value());
    ASSERT_FALSE(fs::exists(state / "model.ckpt")) << "the training ended before the kill: nothing was tested";
  }

  // 2. Restarted with the same arguments, it receives the request again and answers it.
  {
    fs::create_directories(out / "second");
    auto second = start_service("model_trainer", out / "second", args);
    bool answered = false;
    wait_for([&] {
      models.take_each([&](const msgs::Model& m) { answered = answered || (m.request_id == 1 && m.samples == kSamples); });
      return answered;
    }, 300s, 20ms);
    ASSERT_TRUE(answered) << read_file(out / "second" / "model_trainer.log");
    const mt::Checkpoint c = mt::load_checkpoint((state / "model.ckpt").string());
    EXPECT_EQ(c.version, 1u);
    EXPECT_EQ(c.last_request, (mt::RequestKey{1, kSamples}));
    ASSERT_EQ(kill(second.pid(), SIGKILL), 0);
    ASSERT_TRUE(second.wait(10s).has_value());
  }

  // 3. Restarted after answering, it knows the request is answered and trains nothing.
  fs::create_directories(out / "third");
  auto third = start_service("model_trainer", out / "third", args);
  const fs::path log = out / "third" / "model_trainer.log";
  ASSERT_TRUE(wait_for([&] { return log_has(log, "train request 1: 60 samples (60 now): answered already"); }, 60s))
      << read_file(log);
  EXPECT_FALSE(log_has(log, "training on 60")) << read_file(log);
  EXPECT_EQ(mt::load_checkpoint((state / "model.ckpt").string()).version, 1u);
}

}  // namespace
