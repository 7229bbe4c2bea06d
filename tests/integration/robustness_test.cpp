// Services over loopback DDS: temporary obstacles change what the range finder sees, and bad
// messages are logged and dropped without a crash, and a lock-step simulator waits for its
// recorder of true poses. Domains 40, 41 and 86.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "situated/dds/dds.hpp"
#include "situated/launch/process.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
namespace launch = situated::launch;
namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
using namespace std::chrono_literals;

namespace {
using situated::test::out_dir;
using situated::test::read_file;
launch::Process start(const std::string& name, const fs::path& out, std::vector<std::string> args) {
  return situated::test::start_service(name, out, std::move(args));
}

// The forward beam of the latest scan within the timeout, NaN if none came.
float latest_forward(dds::Reader<msgs::LaserScan>& rd, std::chrono::milliseconds timeout) {
  float v = std::numeric_limits<float>::quiet_NaN();
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    rd.take_each([&](const msgs::LaserScan& s) {
      if (s.ranges._length == 24) v = std::min(s.ranges._buffer[11], s.ranges._buffer[12]);
    });
    std::this_thread::sleep_for(20ms);
  }
  return v;
}
}  // namespace

TEST(Obstacles, AddedAndRemovedAtRunTime) {
  const int domain = 40;
  const fs::path out = out_dir("obstacles");
  // paper-room's start is (0.5, 0.5) facing +y; the west corridor is open for 2.5 m ahead.
  launch::Process sim = start("world_simulator", out, {"--domain", std::to_string(domain), "--workspace", "paper-room"});
  dds::Participant p(domain);
  dds::Reader<msgs::LaserScan> scans(p, dds::ros_topic_name("", topics::kScan),
                                     dds::QosProfile::reader_for(topics::qos(topics::kScan, false)));
  dds::Writer<msgs::Obstacle> obst(p, dds::ros_topic_name("", topics::kObstacles), topics::qos(topics::kObstacles, false));
  ASSERT_TRUE(obst.wait_for_matched(1, 10s));
  const float before = latest_forward(scans, 1500ms);
  ASSERT_TRUE(std::isfinite(before)) << read_file(out / "world_simulator.log");
  EXPECT_GT(before, 2.0f);

  msgs::Obstacle o{};
  o.id = 3;
  o.action = msgs::obstacle::kAdd;
  o.shape = msgs::obstacle::kCircle;
  o.x = 0.5;
  o.y = 1.5;
  o.radius = 0.2;
  obst.write(o);
  const float blocked = latest_forward(scans, 1500ms);
  EXPECT_NEAR(blocked, 1.0f - 0.2f, 0.05f);

  msgs::Obstacle bad = o;  // a bad message is dropped, the obstacle stays
  bad.action = msgs::obstacle::kAdd;
  bad.radius = std::numeric_limits<double>::quiet_NaN();
  obst.write(bad);
  EXPECT_NEAR(latest_forward(scans, 800ms), 0.8f, 0.05f);

  msgs::Obstacle rm{};
  rm.id = 3;
  rm.action = msgs::obstacle::kRemove;
  obst.write(rm);
  EXPECT_NEAR(latest_forward(scans, 1500ms), before, 0.05f);
  EXPECT_TRUE(sim.running());
  EXPECT_EQ(sim.stop(), 0);
  EXPECT_NE(read_file(out / "world_simulator.log").find("dropped an obstacle message"), std::string::npos);
}

TEST(BadMessages, ServicesLogAndDropThem) {
  const int domain = 41;
  const std::string dom = std::to_string(domain);
  const fs::path out = out_dir("bad-messages");
  // Lock-step: reliable readers, so every bad message surely arrives.
  launch::Process driver = start("sensor_driver", out, {"--domain", dom, "--lockstep"});
  launch::Process detector = start("branch_detector", out, {"--domain", dom, "--lockstep"});
  dds::Participant p(domain);
  dds::Reader<msgs::Twist> cmd_r(p, dds::ros_topic_name("", topics::kCmdVel), topics::qos(topics::kCmdVel, true));
  dds::Writer<msgs::LaserScan> scan_w(p, dds::ros_topic_name("", topics::kScan), topics::qos(topics::kScan, true));
  dds::Writer<msgs::RangeProfile> prof_w(p, dds::ros_topic_name("", topics::kRangeProfile), topics::qos(topics::kRangeProfile, true));
  dds::Writer<msgs::Odometry> odom_w(p, dds::ros_topic_name("", topics::kOdom), topics::qos(topics::kOdom, true));
  dds::Reader<msgs::RangeProfile> prof_r(p, dds::ros_topic_name("", topics::kRangeProfile),
                                         dds::QosProfile::reader_for(topics::qos(topics::kRangeProfile, false)));
  ASSERT_TRUE(cmd_r.wait_for_matched(1, 10s));
  ASSERT_TRUE(scan_w.wait_for_matched(1, 10s));
  ASSERT_TRUE(prof_w.wait_for_matched(2, 10s));  // the detector and our own reader
  ASSERT_TRUE(odom_w.wait_for_matched(1, 10s));
  ASSERT_TRUE(prof_r.wait_for_matched(1, 10s));

  // A scan with no beams, and one with a NaN increment.
  msgs::LaserScan empty{};
  scan_w.write(empty);
  std::vector<float> r(24, 2.0f);
  msgs::LaserScan nan_inc{};
  nan_inc.angle_increment = std::numeric_limits<float>::quiet_NaN();
  msgs::borrow(nan_inc.ranges, r);
  scan_w.write(nan_inc);
  // Profiles of different sizes, with NaN, and with a maximum out of range.
  std::vector<float> a(24, 1.0f), b(10, 1.0f), c(24, std::numeric_limits<float>::quiet_NaN());
  std::vector<int32_t> bad_max{99};
  msgs::RangeProfile sizes{};
  msgs::borrow(sizes.ranges, a);
  msgs::borrow(sizes.profile, b);
  prof_w.write(sizes);
  msgs::RangeProfile nans{};
  msgs::borrow(nans.ranges, a);
  msgs::borrow(nans.profile, c);
  prof_w.write(nans);
  msgs::RangeProfile outside{};
  msgs::borrow(outside.ranges, a);
  msgs::borrow(outside.profile, a);
  msgs::borrow(outside.maxima, bad_max);
  prof_w.write(outside);
  msgs::Odometry odom_nan{};
  odom_nan.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  odom_w.write(odom_nan);

  // Then a good scan still gets through the driver.
  msgs::LaserScan good{};
  good.angle_min = static_cast<float>(-80.0 * M_PI / 180.0);
  good.angle_increment = static_cast<float>(160.0 * M_PI / 180.0 / 23.0);
  good.range_min = 0.2f;
  good.range_max = 5.0f;
  msgs::borrow(good.ranges, r);
  std::string probe = "probe";
  msgs::borrow(good.header.frame_id, probe);
  bool got = false;
  for (int k = 0; k < 50 && !got; ++k) {
    scan_w.write(good);
    std::this_thread::sleep_for(100ms);
    prof_r.take_each([&](const msgs::RangeProfile& m) {
      got = got || (m.profile._length == 24 && m.header.frame_id && std::string(m.header.frame_id) == "probe");
    });
  }
  EXPECT_TRUE(got) << "no profile after bad input:\n" << read_file(out / "sensor_driver.log");
  // Every bad message logged as dropped, and both services still running after that.
  const std::vector<std::pair<std::string, std::string>> drops{
      {"sensor_driver.log", "dropped a scan: ranges is empty"},
      {"sensor_driver.log", "dropped a scan: angle_min/angle_increment"},
      {"branch_detector.log", "dropped a range profile: profile/ranges empty or of different sizes"},
      {"branch_detector.log", "dropped a range profile: NaN or inf"},
      {"branch_detector.log", "dropped a range profile: maxima index out of range"},
      {"branch_detector.log", "dropped an odometry message"}};
  auto all_logged = [&] {
    return std::all_of(drops.begin(), drops.end(), [&](const auto& d) {
      return read_file(out / d.first).find(d.second) != std::string::npos;
    });
  };
  for (const auto until = std::chrono::steady_clock::now() + 10s; !all_logged() && std::chrono::steady_clock::now() < until;)
    std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(driver.running());
  EXPECT_TRUE(detector.running());
  EXPECT_EQ(driver.stop(), 0);
  EXPECT_EQ(detector.stop(), 0);
  for (const auto& [log, line] : drops) EXPECT_NE(read_file(out / log).find(line), std::string::npos) << read_file(out / log);
}

// A lock-step simulator with wait_truth_subscribers holds its first scan until that many readers
// hear /ground_truth, though its scan reader and commander are there: the recorder of true poses
// gets the pose of every scan from the first. Domain 86.
TEST(LockStepStart, FirstScanWaitsForTheTruthReader) {
  const int domain = 86;
  const fs::path out = out_dir("lockstep-truth");
  launch::Process sim = start("world_simulator", out, {"--domain", std::to_string(domain), "--lockstep", "--workspace",
                                                        "paper-room", "--wait_truth_subscribers", "1"});
  dds::Participant p(domain);
  dds::Reader<msgs::LaserScan> scans(p, dds::ros_topic_name("", topics::kScan),
                                     dds::QosProfile::reader_for(topics::qos(topics::kScan, true)));
  // A commander as the branch detector is one: set-points and twists.
  dds::Writer<msgs::Twist> cmd(p, dds::ros_topic_name("", topics::kCmdVel), topics::qos(topics::kCmdVel, true));
  dds::Writer<msgs::MotionCommand> motion(p, dds::ros_topic_name("", topics::kCmdMotion),
                                          topics::qos(topics::kCmdMotion, true));
  ASSERT_TRUE(scans.wait_for_matched(1, 10s) && cmd.wait_for_matched(1, 10s) && motion.wait_for_matched(1, 10s))
      << read_file(out / "world_simulator.log");
  // All matched here, so without the hold the first scan would come within these 2 s.
  size_t early = 0;
  const auto until = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < until) {
    scans.take_each([&](const msgs::LaserScan&) { ++early; });
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(early, 0u) << "a scan before any /ground_truth reader";

  dds::Reader<msgs::Odometry> truth(p, dds::ros_topic_name("", topics::kGroundTruth),
                                    dds::QosProfile::reader_for(topics::qos(topics::kGroundTruth, true)));
  std::optional<double> first_truth, first_scan;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((!first_truth || !first_scan) && std::chrono::steady_clock::now() < deadline) {
    truth.take_each([&](const msgs::Odometry& m) {
      if (!first_truth) first_truth = msgs::from_stamp(m.header.stamp);
    });
    scans.take_each([&](const msgs::LaserScan& m) {
      if (!first_scan) first_scan = msgs::from_stamp(m.header.stamp);
    });
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(first_truth && first_scan) << read_file(out / "world_simulator.log");
  EXPECT_EQ(*first_truth, 0.0);  // the truth of the very first scan
  EXPECT_EQ(*first_scan, 0.0);
}
