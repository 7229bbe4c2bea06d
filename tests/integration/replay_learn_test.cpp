// A recording replayed through the learning services gives the same model as the live run:
// the branch events of a live learning run are recorded to MCAP; played back into a fresh
// Kohonen encoder and model trainer (no simulator, no detector) and trained on the same number
// of samples, they give the same codebook and the same weights.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "situated/dds/dds.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;
using situated::test::start_situated;
using situated::test::wait_for;
namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace mt = situated::model_trainer;

namespace {
constexpr int kLiveDomain = 51;    // this test's two DDS domains
constexpr int kReplayDomain = 52;
constexpr int kSamples = 49;       // the one trial, trained on request
const std::string kSeed = "3";
const std::string kIterations = "3000";
}  // namespace

TEST(ReplayLearn, RecordedEventsGiveTheSameModelAsTheLiveRun) {
  const fs::path out = out_dir("replay-learn");
  const fs::path live = out / "live", replay = out / "replay";
  const fs::path file = out / "live.mcap";

  // 1. The live run, its branch events recorded (the detector waits for both the encoder and
  //    the recorder before the robot moves, so that the recording misses nothing).
  auto recorder = start_situated(out, "record.log", {"record", "-o", file.string(), "/branch_event", "--lockstep",
                                                     "--domain", std::to_string(kLiveDomain)});
  auto learn = start_situated(out, "learn.log",
                              {"experiment", "learn", "--workspace", "t-maze", "--seed", kSeed, "--recipe", "paper",
                               "--trials", std::to_string(kSamples), "--tests", "1", "--iterations", kIterations,
                               "--max-runs", "1",
                               "--domain", std::to_string(kLiveDomain), "--out", live.string(), "--no-plot", "--set",
                               "branch_detector.wait_event_subscribers=2"});
  const auto learned = learn.wait(300s);
  ASSERT_TRUE(learned.has_value()) << read_file(out / "learn.log");
  ASSERT_EQ(*learned, 0) << read_file(out / "learn.log");
  ASSERT_EQ(kill(recorder.pid(), SIGINT), 0);
  ASSERT_EQ(recorder.wait(30s).value_or(-1), 0) << read_file(out / "record.log");
  const mt::Checkpoint live_model = mt::load_checkpoint((live / "state" / "trainer" / "model.ckpt").string());
  ASSERT_EQ(live_model.samples, static_cast<uint32_t>(kSamples));

  // 2. The learning services alone, fresh, with the live run's parameters, fed the recording.
  fs::create_directories(replay / "state");
  const std::vector<std::string> common{"--domain", std::to_string(kReplayDomain), "--lockstep"};
  auto with = [&](std::vector<std::string> own) {
    own.insert(own.begin(), common.begin(), common.end());
    return own;
  };
  auto trainer = start_service("model_trainer", replay,
                               with({"--state_dir", (replay / "state" / "trainer").string(), "--train_at", "",
                                     "--train.mode", "closed_loop_free_c0", "--train.iterations", kIterations,
                                     "--max_runs", "1", "--train.seed", kSeed}));
  auto encoder = start_service("kohonen_encoder", replay,
                               with({"--state_dir", (replay / "state" / "encoder").string(), "--train_after",
                                     std::to_string(kSamples), "--train.seed", kSeed}));
  dds::Participant participant(kReplayDomain);
  namespace t = msgs::topics;
  dds::QosProfile keep_all = dds::QosProfile::reader_for(t::qos(t::kSensoryInput, true));
  keep_all.depth = 0;
  dds::Reader<msgs::SensoryInput> inputs(participant, dds::ros_topic_name("", t::kSensoryInput), keep_all);
  dds::Reader<msgs::Model> models(participant, dds::ros_topic_name("", t::kModel),
                                  dds::QosProfile::reader_for(t::qos(t::kModel, true)));
  dds::Writer<msgs::TrainRequest> train_out(participant, dds::ros_topic_name("", t::kTrainRequest),
                                            t::qos(t::kTrainRequest, true));
  ASSERT_TRUE(train_out.wait_for_matched(1, 20s)) << "the trainer did not come up";
  auto player = start_situated(out, "replay.log", {"replay", file.string(), "--fast", "--lockstep", "--domain",
                                                    std::to_string(kReplayDomain), "--wait-timeout", "20"});
  ASSERT_EQ(player.wait(120s).value_or(-1), 0) << read_file(out / "replay.log");
  size_t seen = 0;
  wait_for([&] {
    inputs.take_each([&](const msgs::SensoryInput&) { ++seen; });
    return seen >= static_cast<size_t>(kSamples);
  }, 60s, 20ms);
  ASSERT_GE(seen, static_cast<size_t>(kSamples)) << "the encoder did not encode the replayed events";
  // The trainer may not have them all yet: a request waits until the dataset holds its samples.
  msgs::TrainRequest req{};
  req.id = 1;
  req.samples = kSamples;
  train_out.write(req);
  bool answered = false;
  wait_for([&] {
    models.take_each([&](const msgs::Model& m) { answered = answered || m.request_id == 1; });
    return answered;
  }, 120s, 50ms);
  ASSERT_TRUE(answered) << read_file(replay / "model_trainer.log");
  const mt::Checkpoint replayed = mt::load_checkpoint((replay / "state" / "trainer" / "model.ckpt").string());

  // 3. The same codebook and the same model.
  EXPECT_EQ(read_file(replay / "state" / "encoder" / "codebook.bin"), read_file(live / "state" / "encoder" / "codebook.bin"));
  EXPECT_EQ(replayed.samples, live_model.samples);
  ASSERT_EQ(replayed.params.size(), live_model.params.size());
  EXPECT_GT(live_model.params.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((replayed.params - live_model.params).cwiseAbs().maxCoeff(), 0.0) << "the weights differ";
  EXPECT_EQ(replayed.mse_per_output_unit, live_model.mse_per_output_unit);
}
