// The body over DDS, end to end: `situated experiment wander` starts world_simulator,
// sensor_driver and branch_detector as processes on loopback DDS in lock-step mode.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/launch/process.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace launch = situated::launch;

namespace {
const std::string kBin = SITUATED_BIN_DIR;
const std::string kShared = SITUATED_SOURCE_DIR "/tests/data/maps";

using situated::test::out_dir;
using situated::test::read_file;

// Runs the wander experiment; returns wander.json (or fails the test).
json wander(const std::string& workspace, int domain, uint64_t seed, int events, const std::string& tag,
            const std::vector<std::string>& extra = {}) {
  const fs::path out = out_dir(tag);
  launch::ProcessSpec spec;
  spec.name = "situated experiment wander";
  spec.program = kBin + "/situated";
  spec.args = {"experiment", "wander", "--workspace", workspace, "--events", std::to_string(events), "--seed",
               std::to_string(seed), "--domain", std::to_string(domain), "--out", out.string(), "--timeout", "240",
               "--no-plot"};
  spec.args.insert(spec.args.end(), extra.begin(), extra.end());
  spec.log_file = (out / "experiment.log").string();
  launch::Process p(spec);
  const auto rc = p.wait(std::chrono::seconds(300));
  if (!rc) p.stop();
  const std::string text = read_file(out / "experiment.log");
  EXPECT_TRUE(rc.has_value()) << "wander did not finish:\n" << text;
  EXPECT_EQ(rc.value_or(-1), 0) << text;
  std::ifstream in(out / "wander.json");
  if (!in) {
    ADD_FAILURE() << "no wander.json for " << workspace << ":\n" << text;
    return json::object();
  }
  return json::parse(in);
}

void expect_well_formed(const json& w, int events) {
  ASSERT_TRUE(w.contains("event_list")) << w.dump();
  EXPECT_EQ(w["events"].get<int>(), events);
  EXPECT_EQ(w["collisions"].get<int>(), 0) << "the robot touched a wall";
  EXPECT_GT(w["branch_events"].get<int>(), 0);
  EXPECT_GT(w["terminal_events"].get<int>(), 0);
  EXPECT_EQ(w["branch_events"].get<int>() + w["terminal_events"].get<int>(), events);
  EXPECT_GT(w["sim_seconds"].get<double>(), 0.0);
  EXPECT_GT(w["scans_per_wall_second"].get<double>(), 0.0);
  EXPECT_EQ(w["event_digest"].get<std::string>().size(), 16u);
  const auto& list = w["event_list"];
  ASSERT_EQ(static_cast<int>(list.size()), events);
  double last_stamp = -1.0;
  for (size_t i = 0; i < list.size(); ++i) {
    const auto& e = list[i];
    EXPECT_EQ(e["seq"].get<size_t>(), i);
    const std::string kind = e["kind"];
    EXPECT_TRUE(kind == "branch" || kind == "terminal");
    const int x = e["decision"];
    EXPECT_TRUE(x == 0 || x == 1);
    const double d = e["travel_distance"];
    EXPECT_TRUE(std::isfinite(d) && d >= 0.0 && d < 50.0) << d;
    EXPECT_GT(e["stamp"].get<double>(), last_stamp);
    last_stamp = e["stamp"];
    EXPECT_FALSE(e["x"].is_null()) << "no ground truth at the event's time";
    EXPECT_TRUE(e["yaw"].is_number() && std::abs(e["yaw"].get<double>()) <= 3.1416) << e["yaw"];
    ASSERT_EQ(e["profile"].size(), 24u) << "the event's range profile (24 beams)";
    for (const auto& r : e["profile"]) EXPECT_TRUE(r.get<double>() >= 0.2 - 1e-6 && r.get<double>() <= 5.0 + 1e-6) << r;
  }
}
}  // namespace

struct WanderCase {
  std::string workspace;
  int domain;
  uint64_t seed = 1;
};

class WanderWorkspaces : public ::testing::TestWithParam<WanderCase> {};

TEST_P(WanderWorkspaces, HundredEventsNoCollisionBothKinds) {
  const WanderCase& c = GetParam();
  const std::string tag = "wander-" + fs::path(c.workspace).stem().string();
  const json w = wander(c.workspace, c.domain, c.seed, 100, tag);
  expect_well_formed(w, 100);
}

INSTANTIATE_TEST_SUITE_P(Shipped, WanderWorkspaces,
                         ::testing::Values(WanderCase{"paper-room", 30}, WanderCase{"t-maze", 31},
                                           WanderCase{"loop-corridors", 32},
                                           WanderCase{kShared + "/turtlebot3_world.yaml", 33},
                                           // depot is a 30 x 15 m open warehouse: its only dead
                                           // ends for this robot are the thin posts among the
                                           // shelves (x 16-26, y 8-13). Seed 1 starts the robot in
                                           // the open east and it meets none in 100 events; with the
                                           // defaults (tie margin 0.2 m, edge beams 2, opening gap
                                           // 0.3 m) seed 3 meets two, seeds 2, 4, 7, 9 and 10 one
                                           // (measured), seeds 5, 6 and 8 none.
                                           WanderCase{kShared + "/depot.yaml", 34, 3}),
                         [](const auto& param_info) {
                           std::string n = fs::path(param_info.param.workspace).stem().string();
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// --set reaches the body's services (a 12-beam profile in every event); a bad entry is refused
// before any service starts, naming it.
TEST(WanderSet, ReachesTheServicesAndBadEntriesAreNamed) {
  const json w = wander("t-maze", 39, 1, 20, "wander-set", {"--set", "sensor_driver.profile.beams=12"});
  ASSERT_EQ(w["event_list"].size(), 20u);
  for (const auto& e : w["event_list"]) EXPECT_EQ(e["profile"].size(), 12u);
  for (const std::string bad : {"sensor_driver.profile.no_such=1", "model_trainer.sizes.hidden=3"}) {
    const fs::path out = out_dir("wander-set-bad");
    launch::ProcessSpec spec;
    spec.name = "situated experiment wander (bad --set)";
    spec.program = kBin + "/situated";
    spec.args = {"experiment", "wander", "--workspace", "t-maze", "--events", "5", "--domain", "39", "--out", out.string(),
                 "--set", bad};
    spec.log_file = (out / "experiment.log").string();
    launch::Process p(spec);
    const auto rc = p.wait(std::chrono::seconds(60));
    if (!rc) p.stop();
    EXPECT_NE(rc.value_or(0), 0) << bad;
    EXPECT_NE(read_file(out / "experiment.log").find(bad), std::string::npos) << read_file(out / "experiment.log");
  }
}

TEST(WanderDeterminism, SameSeedSameEventSequence) {
  const json a = wander("paper-room", 35, 7, 60, "det-a");
  const json b = wander("paper-room", 36, 7, 60, "det-b");
  const json c = wander("paper-room", 37, 8, 60, "det-c");
  ASSERT_TRUE(a.contains("event_digest") && b.contains("event_digest") && c.contains("event_digest"));
  EXPECT_EQ(a["event_digest"], b["event_digest"]);
  EXPECT_EQ(a["event_list"], b["event_list"]);
  EXPECT_EQ(a["path_m"], b["path_m"]);  // up to the last event, however long the simulator ran on
  EXPECT_GT(a["path_m"].get<double>(), 0.0);
  EXPECT_NE(a["event_digest"], c["event_digest"]);
}

// The base tracking its set-points between scans (/cmd_motion) is as deterministic in lock-step,
// and its run differs from the held-twist body's.
TEST(WanderDeterminism, BaseTrackingIsDeterministicToo) {
  const std::vector<std::string> body{"--set", "branch_detector.base_tracking=true", "--set",
                                      "branch_detector.interpolate_events=true"};
  const json a = wander("paper-room", 53, 7, 40, "det-track-a", body);
  const json b = wander("paper-room", 54, 7, 40, "det-track-b", body);
  const json held = wander("paper-room", 55, 7, 40, "det-track-held");
  ASSERT_TRUE(a.contains("event_digest") && b.contains("event_digest") && held.contains("event_digest"));
  EXPECT_EQ(a["event_list"], b["event_list"]);
  EXPECT_NE(a["event_digest"], held["event_digest"]);
  EXPECT_EQ(a["collisions"].get<int>(), 0);
}

// /ground_truth is for evaluation only: with the body's services running, no reader of it exists.
TEST(GroundTruth, NoServiceSubscribesToIt) {
  const int domain = 38;
  const std::string dom = std::to_string(domain);
  std::vector<launch::Process> procs;
  const fs::path out = out_dir("ground-truth");
  for (const std::string name : {"world_simulator", "sensor_driver", "branch_detector"})
    procs.push_back(situated::test::start_service(name, out, {"--domain", dom}));
  situated::dds::Participant participant(domain);
  const dds_entity_t sub_reader = dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  ASSERT_GT(sub_reader, 0);
  const dds_entity_t pub_reader = dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  ASSERT_GT(pub_reader, 0);
  // Wait until discovery shows every service's endpoints: the simulator's ground-truth writer
  // and the branch detector's range-profile reader.
  std::set<std::string> readers, writers;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  auto collect = [](dds_entity_t rd, std::set<std::string>& names) {
    void* samples[64] = {nullptr};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_read(rd, samples, infos, 64, 64);
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE)
        names.insert(static_cast<dds_builtintopic_endpoint_t*>(samples[i])->topic_name);
    if (n > 0) dds_return_loan(rd, samples, n);
  };
  while (std::chrono::steady_clock::now() < until) {
    readers.clear();
    writers.clear();
    collect(sub_reader, readers);
    collect(pub_reader, writers);
    if (writers.count("rt/ground_truth") && readers.count("rt/range_profile") && readers.count("rt/scan") &&
        readers.count("rt/cmd_vel"))
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(writers.count("rt/ground_truth")) << "the simulator's /ground_truth writer was never discovered";
  EXPECT_TRUE(readers.count("rt/range_profile")) << "the branch detector was never discovered";
  EXPECT_TRUE(readers.count("rt/odom"));
  EXPECT_FALSE(readers.count("rt/ground_truth")) << "a service subscribes to /ground_truth";
  for (auto& p : procs) EXPECT_EQ(p.stop(), 0) << p.name() << " did not stop cleanly on SIGTERM";
}
