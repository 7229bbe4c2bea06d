// End-to-end tests of `situated echo`, run as a child process (bin/situated). DDS domain 19.
// Each test uses a namespace unique to this process, so parallel runs don't interfere.
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <string>
#include <vector>

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::Child;
using situated::test::unique_name;

namespace {

constexpr dds_domainid_t kDomain = 19;
const std::string kSituated = std::string(SITUATED_BIN_DIR) + "/situated";

std::string describe(const Child& child) {
  return "stdout:\n" + child.out() + "\nstderr:\n" + child.err();
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

// Publishes BranchEvents seq = first, ..., first + n - 1 (after the caller waited for the
// echo's reader to match: a reliable writer then delivers every one of them).
void publish(dds::Writer<msgs::BranchEvent>& writer, uint32_t first, uint32_t n) {
  const std::vector<float> profile{0.5f, std::numeric_limits<float>::quiet_NaN(), 2.0f};
  for (uint32_t seq = first; seq < first + n; ++seq) {
    msgs::BranchEvent e{};
    e.header.stamp.sec = 1000;
    e.header.stamp.nanosec = seq;
    msgs::borrow(e.header.frame_id, "odom");
    e.seq = seq;
    e.kind = msgs::branch_event::kBranch;
    e.decision = static_cast<uint8_t>(seq % 2);
    e.decision_source = msgs::branch_event::kSourceRandom;
    e.travel_distance = 1.25f;
    msgs::borrow(e.profile, profile);
    writer.write(e);
  }
}

// Exactly the lines of BranchEvents seq = first, first + 1, ..., as publish() wrote them.
void expect_branch_event_lines(const std::vector<std::string>& lines, size_t n, uint32_t first) {
  ASSERT_EQ(lines.size(), n);
  for (size_t i = 0; i < lines.size(); ++i) {
    SCOPED_TRACE("line " + std::to_string(i) + ": " + lines[i]);
    const json j = json::parse(lines[i]);  // throws (fails the test) if it is not one JSON object
    ASSERT_TRUE(j.is_object());
    const uint32_t seq = j.at("seq").get<uint32_t>();
    EXPECT_EQ(seq, first + i) << "reliable, in order: none lost, none repeated";
    EXPECT_EQ(j.at("header").at("stamp").at("sec"), 1000);
    EXPECT_EQ(j.at("header").at("stamp").at("nanosec"), seq);
    EXPECT_EQ(j.at("header").at("frame_id"), "odom");
    EXPECT_EQ(j.at("kind"), 0);
    EXPECT_EQ(j.at("decision"), seq % 2);
    EXPECT_EQ(j.at("decision_source"), 0);
    EXPECT_EQ(j.at("travel_distance"), 1.25);
    EXPECT_EQ(j.at("profile"), json::parse("[0.5, null, 2.0]"));
  }
}

}  // namespace

TEST(SituatedEcho, PrintsCountJsonLinesAndExitsZero) {
  const std::string ns = "/" + unique_name("echo");
  Child echo({kSituated, "echo", "/branch_event", "--count", "2", "--timeout", "20", "--domain",
              std::to_string(kDomain), "--namespace", ns});
  dds::Participant pp(kDomain);
  auto writer = topics::make_writer<msgs::BranchEvent>(pp, topics::kBranchEvent, false, ns);
  ASSERT_TRUE(writer.wait_for_matched(1, 15s)) << "echo's reader never appeared\n"
                                               << describe(echo);
  publish(writer, 100, 2);
  const auto status = echo.wait(10s);
  ASSERT_TRUE(status.has_value()) << "echo did not exit after 2 messages\n" << describe(echo);
  EXPECT_EQ(exit_code(*status), 0) << describe(echo);
  expect_branch_event_lines(echo.lines(), 2, 100);
  EXPECT_EQ(echo.out().back(), '\n');
}

TEST(SituatedEcho, DomainFromEnvironment) {
  const std::string ns = "/" + unique_name("echo");
  Child echo({kSituated, "echo", "branch_event", "-n", "1", "-t", "20", "--namespace", ns},
             {"SITUATED_DOMAIN=" + std::to_string(kDomain)});
  dds::Participant pp(kDomain);
  auto writer = topics::make_writer<msgs::BranchEvent>(pp, topics::kBranchEvent, false, ns);
  ASSERT_TRUE(writer.wait_for_matched(1, 15s)) << describe(echo);
  publish(writer, 7, 1);
  const auto status = echo.wait(10s);
  ASSERT_TRUE(status.has_value()) << describe(echo);
  EXPECT_EQ(exit_code(*status), 0) << describe(echo);
  expect_branch_event_lines(echo.lines(), 1, 7);
}

TEST(SituatedEcho, UnknownTopicFailsListingTheKnownOnes) {
  Child echo({kSituated, "echo", "/no_such_topic", "--domain", std::to_string(kDomain)});
  const auto status = echo.wait(15s);
  ASSERT_TRUE(status.has_value()) << describe(echo);
  EXPECT_EQ(exit_code(*status), 2) << describe(echo);
  EXPECT_TRUE(echo.out().empty()) << describe(echo);
  EXPECT_NE(echo.err().find("unknown topic '/no_such_topic'"), std::string::npos) << describe(echo);
  for (const auto& info : topics::all()) {
    EXPECT_NE(echo.err().find(std::string(info.name)), std::string::npos) << describe(echo);
  }
}

TEST(SituatedEcho, TimeoutBeforeCountFails) {
  const std::string ns = "/" + unique_name("echo");
  const auto start = std::chrono::steady_clock::now();
  Child echo({kSituated, "echo", "/collision", "--count", "1", "--timeout", "0.5", "--domain",
              std::to_string(kDomain), "--namespace", ns});
  const auto status = echo.wait(15s);
  ASSERT_TRUE(status.has_value()) << describe(echo);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 500ms);
  EXPECT_EQ(exit_code(*status), 1) << describe(echo);
  EXPECT_TRUE(echo.out().empty()) << describe(echo);
  EXPECT_NE(echo.err().find("timeout"), std::string::npos) << describe(echo);
  EXPECT_NE(echo.err().find("0 of 1"), std::string::npos) << describe(echo);
}

TEST(SituatedEcho, SigtermEndsAStreamCleanly) {
  const std::string ns = "/" + unique_name("echo");
  // Without --count: a signal is the normal end, exit 0.
  Child stream({kSituated, "echo", "/branch_event", "--domain", std::to_string(kDomain),
                "--namespace", ns});
  // With --count not reached: interrupted, exit 130.
  Child counted({kSituated, "echo", "/branch_event", "--count", "1000", "--domain",
                 std::to_string(kDomain), "--namespace", ns});
  dds::Participant pp(kDomain);
  auto writer = topics::make_writer<msgs::BranchEvent>(pp, topics::kBranchEvent, false, ns);
  ASSERT_TRUE(writer.wait_for_matched(2, 15s)) << describe(stream) << describe(counted);
  publish(writer, 0, 3);
  ASSERT_TRUE(situated::test::eventually([&] {
    stream.pump(10ms);
    counted.pump(10ms);
    return stream.lines().size() == 3 && counted.lines().size() == 3;
  })) << describe(stream) << describe(counted);

  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(stream.pid(), SIGTERM), 0);
  ASSERT_EQ(kill(counted.pid(), SIGINT), 0);
  const auto stream_status = stream.wait(5s);
  const auto counted_status = counted.wait(5s);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  ASSERT_TRUE(stream_status.has_value()) << describe(stream);
  ASSERT_TRUE(counted_status.has_value()) << describe(counted);
  EXPECT_TRUE(WIFEXITED(*stream_status)) << "killed by the signal instead of a clean exit";
  EXPECT_EQ(exit_code(*stream_status), 0) << describe(stream);
  EXPECT_EQ(exit_code(*counted_status), 130) << describe(counted);
  EXPECT_NE(counted.err().find("interrupted"), std::string::npos) << describe(counted);
  expect_branch_event_lines(stream.lines(), 3, 0);
  expect_branch_event_lines(counted.lines(), 3, 0);
}
