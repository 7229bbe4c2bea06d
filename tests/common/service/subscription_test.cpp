// Tests of service::Subscription over loopback DDS (domain 84): messages reach the handler once
// started, a handler that throws drops that message only (counted and logged), and a topic
// registered with another type is refused.
#include "situated/service/subscription.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "../dds/test_support.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/types.hpp"

namespace situated::service {
namespace {

constexpr dds_domainid_t kDomain = 84;
using namespace std::chrono_literals;

struct Fixture {
  dds::Participant participant{kDomain};
  dds::ShutdownGuard shutdown;
  std::ostringstream log_text;
  Context ctx{"subscription_test", "/" + test::unique_name("sub"), false, participant, shutdown,
              std::make_shared<spdlog::logger>("subscription_test",
                                               std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text))};
};

msgs::LaserScan scan_with(std::vector<float>& ranges, uint32_t sec) {
  msgs::LaserScan s{};
  s.header.stamp.sec = static_cast<int32_t>(sec);
  s.angle_increment = 0.1f;
  msgs::borrow(s.ranges, ranges);
  return s;
}

TEST(Subscription, HandsEveryMessageToTheHandlerAndDropsOnlyTheOneItRefuses) {
  Fixture f;
  std::mutex mu;
  std::vector<int32_t> seen;
  Subscription<msgs::LaserScan> sub(f.ctx, msgs::topics::kScan, "a scan", mu, [&](const msgs::LaserScan& m) {
    if (m.ranges._length == 0) throw Dropped("ranges is empty");
    seen.push_back(m.header.stamp.sec);
  });
  sub.start();
  auto out = msgs::topics::make_writer<msgs::LaserScan>(f.participant, msgs::topics::kScan, false, f.ctx.ns);
  ASSERT_TRUE(out.wait_for_matched(1, 10s));
  std::vector<float> some{1.0f, 2.0f}, none;
  out.write(scan_with(some, 1));
  out.write(scan_with(none, 2));
  out.write(scan_with(some, 3));
  ASSERT_TRUE(test::eventually([&] {
    std::lock_guard<std::mutex> lock(mu);
    return seen.size() + sub.dropped() >= 3;
  }));
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_EQ(seen, (std::vector<int32_t>{1, 3}));
  EXPECT_EQ(sub.dropped(), 1u);
  f.ctx.log->flush();
  EXPECT_NE(f.log_text.str().find("dropped a scan: ranges is empty"), std::string::npos) << f.log_text.str();
  EXPECT_EQ(sub.topic_name(), f.ctx.topic(msgs::topics::kScan));
}

TEST(Subscription, TakesOnlyWhenAskedBeforeItIsStarted) {
  Fixture f;
  std::mutex mu;
  int seen = 0;
  Subscription<msgs::LaserScan> sub(f.ctx, msgs::topics::kScan, "a scan", mu, [&](const msgs::LaserScan&) { ++seen; });
  auto out = msgs::topics::make_writer<msgs::LaserScan>(f.participant, msgs::topics::kScan, false, f.ctx.ns);
  ASSERT_TRUE(out.wait_for_matched(1, 10s));
  std::vector<float> some{1.0f};
  out.write(scan_with(some, 1));
  size_t taken = 0;
  ASSERT_TRUE(test::eventually([&] {
    std::lock_guard<std::mutex> lock(mu);
    taken += sub.take_all();
    return taken >= 1;
  }));
  EXPECT_EQ(seen, 1);
}

TEST(Subscription, RefusesATopicRegisteredWithAnotherType) {
  Fixture f;
  std::mutex mu;
  auto make = [&] {
    Subscription<msgs::LaserScan> sub(f.ctx, msgs::topics::kOdom, "odometry", mu, [](const msgs::LaserScan&) {});
  };
  EXPECT_THROW(make(), std::invalid_argument);
  auto unknown = [&] {
    Subscription<msgs::LaserScan> sub(f.ctx, "/no_such_topic", "a scan", mu, [](const msgs::LaserScan&) {});
  };
  EXPECT_THROW(unknown(), msgs::topics::UnknownTopic);
}

}  // namespace
}  // namespace situated::service
