// DDS Security (opt-in) over loopback: `situated security init` makes the files; participants
// with them authenticate and encrypt; a participant without them, or one whose permissions do
// not allow a topic, gets nothing through. DDS domains 77 (secured) and 78 (the clear control).
#include <gtest/gtest.h>

#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/launch/process.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace t = situated::msgs::topics;

namespace {

constexpr dds_domainid_t kSecure = 77, kClear = 78;
constexpr const char* kMarker = "SITUATED-PLAN-MARKER-4711";

// One `situated security init` per test (each test is a process of its own; ctest runs some
// side by side), in a folder of the test's name.
const fs::path& security_dir() {
  static const fs::path dir = [] {
    const fs::path out =
        situated::test::out_dir(std::string("security-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    auto p = situated::test::start_situated(out, "init.log", {"security", "init", (out / "sec").string()});
    const auto rc = p.wait(120s);
    EXPECT_TRUE(rc.has_value() && *rc == 0) << situated::test::read_file(out / "init.log");
    return out / "sec";
  }();
  return dir;
}

std::optional<dds::Security> as(const std::string& identity) { return dds::Security{security_dir(), identity}; }

int run_openssl(const std::vector<std::string>& args, const fs::path& log) {
  situated::launch::Process p(situated::launch::ProcessSpec{"openssl", "/usr/bin/openssl", args, log.string(), {}, false});
  return p.wait(30s).value_or(-1);
}

// `situated ARGS` as a process of its own: with the security directory (as `identity`, default
// the tool's own) or without any.
situated::launch::Process start_tool(const fs::path& out, const std::string& name, std::vector<std::string> args, bool secure,
                                     const std::string& identity = "") {
  std::vector<std::string> env;
  if (secure) env.push_back("SITUATED_SECURITY=" + security_dir().string());
  if (!identity.empty()) env.push_back("SITUATED_SECURITY_IDENTITY=" + identity);
  fs::remove(out / (name + ".log"));
  return situated::launch::Process(situated::launch::ProcessSpec{name, situated::launch::find_binary("situated"), std::move(args),
                                                                 (out / (name + ".log")).string(), std::move(env), false});
}

msgs::Plan plan(uint32_t id, std::string& planner) {
  msgs::Plan m{};
  m.id = id;
  m.planner = planner.data();
  return m;
}

// Writes plans carrying the marker, one per `period`, until `listener` exits; its exit code.
int write_plans_until_exit(dds::Writer<msgs::Plan>& w, situated::launch::Process& listener, std::chrono::milliseconds period) {
  std::string planner = kMarker;
  uint32_t id = 0;
  EXPECT_TRUE(situated::test::wait_for(
      [&] {
        w.write(plan(++id, planner));
        return !listener.running();
      },
      60s, period));
  return listener.exit_code().value_or(-1);
}


constexpr const char* kSentinel = "SITUATED-CAPTURE-SENTINEL";

// Counts the loopback frames holding `marker` while it runs (AF_PACKET; needs CAP_NET_RAW).
// Frames are read in order, so once the sentinel (a datagram to 127.0.0.1's discard port, sent
// by sentinel()) has been read, every frame sent before it has been too.
class LoopbackCapture {
 public:
  explicit LoopbackCapture(std::string marker) : marker_(std::move(marker)) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    const int buffer = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  void sentinel() const {
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(9);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::sendto(s, kSentinel, std::strlen(kSentinel), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ::close(s);
  }
  bool sentinel_seen() const { return sentinel_seen_; }
  // Frames the kernel dropped for a full buffer since the last call.
  unsigned drops() const {
    tpacket_stats st{};
    socklen_t len = sizeof st;
    return ::getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &st, &len) == 0 ? st.tp_drops : 0u;
  }
  int hits() const { return hits_; }
  long bytes() const { return bytes_; }

 private:
  void loop() {
    std::string frame(65536, '\0');
    while (!stop_) {
      const ssize_t n = ::recv(fd_, frame.data(), frame.size(), 0);
      if (n <= 0) continue;
      bytes_ += n;
      const std::string_view f(frame.data(), static_cast<size_t>(n));
      if (f.find(marker_) != std::string_view::npos) ++hits_;
      if (f.find(kSentinel) != std::string_view::npos) sentinel_seen_ = true;
    }
  }
  std::string marker_;
  int fd_ = -1;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> hits_{0};
  std::atomic<bool> sentinel_seen_{false};
  std::atomic<long> bytes_{0};
};

}  // namespace

TEST(SecurityInit, MakesAnAuthorityIdentitiesAndSignedDocuments) {
  const fs::path dir = security_dir();
  const fs::path log = dir.parent_path() / "openssl.log";
  ASSERT_TRUE(fs::exists(dir / "ca.pem"));
  EXPECT_EQ(run_openssl({"smime", "-verify", "-in", (dir / "governance.p7s").string(), "-CAfile", (dir / "ca.pem").string(), "-out",
                         "/dev/null"},
                        log),
            0)
      << situated::test::read_file(log);
  for (const char* who : {"world_simulator", "sensor_driver", "branch_detector", "kohonen_encoder", "model_trainer", "situator",
                          "chaotic_planner", "situated", "observer"}) {
    const fs::path id = dir / "identities" / who;
    EXPECT_EQ(run_openssl({"verify", "-CAfile", (dir / "ca.pem").string(), (id / "cert.pem").string()}, log), 0)
        << who << ": " << situated::test::read_file(log);
    EXPECT_EQ(run_openssl({"smime", "-verify", "-in", (id / "permissions.p7s").string(), "-CAfile", (dir / "ca.pem").string(),
                           "-out", "/dev/null"},
                          log),
              0)
        << who << ": " << situated::test::read_file(log);
    EXPECT_EQ(fs::status(id / "key.pem").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none) << who;
  }
  // Made once: a second init of the same directory is refused, naming it.
  const fs::path out = dir.parent_path();
  auto again = situated::test::start_situated(out, "again.log", {"security", "init", dir.string()});
  EXPECT_NE(again.wait(60s).value_or(0), 0);
  EXPECT_NE(situated::test::read_file(out / "again.log").find("holds a certificate authority already"), std::string::npos);
}

// Cyclone secures a domain per process, from its first participant, and delivers between
// participants of one process without the network: each identity below is a process of its own.
TEST(Security, AStrangerGetsNoPlanAndItsGoalNeverArrivesWhileAuthenticatedOnesDo) {
  const fs::path out = security_dir().parent_path();
  dds::Participant planner(kSecure, as("chaotic_planner"));
  dds::Writer<msgs::Plan> plans_out(planner, dds::ros_topic_name("", t::kPlan), t::qos(t::kPlan, true));
  dds::Reader<msgs::Goal> goals_in(planner, dds::ros_topic_name("", t::kGoal), t::qos(t::kGoal, true));
  const std::string domain = std::to_string(kSecure);
  auto user = start_tool(out, "user-echo", {"echo", "/plan", "--count", "3", "--timeout", "60", "--domain", domain}, true);
  auto stranger = start_tool(out, "stranger-echo", {"echo", "/plan", "--count", "1", "--timeout", "6", "--domain", domain}, false);
  // Plans go out until the authenticated user has heard 3 of them.
  EXPECT_EQ(write_plans_until_exit(plans_out, user, 50ms), 0) << situated::test::read_file(out / "user-echo.log");
  EXPECT_NE(situated::test::read_file(out / "user-echo.log").find(kMarker), std::string::npos);
  // The stranger, on the same domain all the while, heard none.
  const std::optional<int> rc = stranger.wait(30s);
  EXPECT_EQ(rc.value_or(-1), 1) << situated::test::read_file(out / "stranger-echo.log");
  EXPECT_EQ(situated::test::read_file(out / "stranger-echo.log").find(kMarker), std::string::npos);
  // A goal from the stranger never reaches the planner; one from the authenticated user does.
  auto bad = start_tool(out, "stranger-goal", {"goal", "--p", "0.1,0.2,0.3,0.4,0.5", "--id", "100", "--wait", "3", "--domain", domain},
                        false);
  bad.wait(30s);
  auto good = start_tool(out, "user-goal", {"goal", "--p", "0.1,0.2,0.3,0.4,0.5", "--id", "7", "--wait", "4", "--domain", domain},
                         true);
  std::vector<uint32_t> ids;
  EXPECT_TRUE(situated::test::wait_for(
      [&] {
        goals_in.take_each([&](const msgs::Goal& g, const dds_sample_info_t&) { ids.push_back(g.id); });
        return std::find(ids.begin(), ids.end(), 7u) != ids.end();
      },
      30s))
      << situated::test::read_file(out / "user-goal.log");
  good.wait(30s);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 100u), 0) << situated::test::read_file(out / "stranger-goal.log");
}

TEST(Security, AnObserverHearsPlansButMayNotPublishAGoal) {
  const fs::path out = security_dir().parent_path();
  dds::Participant planner(kSecure, as("chaotic_planner"));
  dds::Writer<msgs::Plan> plans_out(planner, dds::ros_topic_name("", t::kPlan), t::qos(t::kPlan, true));
  const std::string domain = std::to_string(kSecure);
  auto observer = start_tool(out, "observer-echo", {"echo", "/plan", "--count", "2", "--timeout", "60", "--domain", domain}, true,
                             "observer");
  EXPECT_EQ(write_plans_until_exit(plans_out, observer, 50ms), 0) << situated::test::read_file(out / "observer-echo.log");
  auto goal = start_tool(out, "observer-goal", {"goal", "--p", "0.1,0.2,0.3,0.4,0.5", "--id", "9", "--wait", "3", "--domain", domain},
                         true, "observer");
  EXPECT_NE(goal.wait(30s).value_or(0), 0);
  const std::string log = situated::test::read_file(out / "observer-goal.log");
  EXPECT_NE(log.find("Not Allowed By Security"), std::string::npos) << log;
}

TEST(Security, AServiceIdentityMayUseOnlyItsOwnTopics) {
  const fs::path out = security_dir().parent_path();
  // The simulator's identity publishes /scan, not /goal.
  auto goal = start_tool(out, "simulator-goal",
                         {"goal", "--p", "0.1,0.2,0.3,0.4,0.5", "--id", "9", "--wait", "3", "--domain", std::to_string(kSecure)}, true,
                         "world_simulator");
  EXPECT_NE(goal.wait(30s).value_or(0), 0);
  const std::string log = situated::test::read_file(out / "simulator-goal.log");
  EXPECT_NE(log.find("Not Allowed By Security"), std::string::npos) << log;
  // Its permissions name its own topics, in any namespace, and /health.
  const std::string permissions = situated::test::read_file(security_dir() / "identities" / "world_simulator" / "permissions.xml");
  for (const char* topic : {"<topic>rt/scan</topic>", "<topic>rt/*/scan</topic>", "<topic>rt/health</topic>", "<topic>rt/obstacles</topic>"})
    EXPECT_NE(permissions.find(topic), std::string::npos) << topic;
  EXPECT_EQ(permissions.find("rt/goal"), std::string::npos);
}

TEST(Security, APlansBytesAreNotInClearOnTheWire) {
  {
    LoopbackCapture probe(kMarker);
    if (!probe.ok()) GTEST_SKIP() << "no packet capture on lo here (needs CAP_NET_RAW)";
  }
  const fs::path out = security_dir().parent_path();
  // Captures while a listener in another process hears 20 plans, until every frame sent
  // meanwhile is read.
  auto run = [&](dds_domainid_t domain, bool secure) {
    LoopbackCapture capture(kMarker);
    dds::Participant a(domain, secure ? as("chaotic_planner") : std::nullopt);
    dds::Writer<msgs::Plan> w(a, dds::ros_topic_name("", t::kPlan), t::qos(t::kPlan, true));
    const std::string name = secure ? "wire-secure" : "wire-clear";
    auto listener = start_tool(out, name, {"echo", "/plan", "--count", "20", "--timeout", "60", "--domain", std::to_string(domain)},
                               secure);
    EXPECT_EQ(write_plans_until_exit(w, listener, 20ms), 0) << situated::test::read_file(out / (name + ".log"));
    EXPECT_TRUE(situated::test::wait_for(
        [&] {
          capture.sentinel();
          return capture.sentinel_seen();
        },
        10s, 50ms))
        << "the capture never read its sentinel";
    EXPECT_EQ(capture.drops(), 0u) << "the capture lost frames";
    return capture.hits();
  };
  // The control: without security the marker is on the wire, and the capture sees it.
  EXPECT_GT(run(kClear, false), 0);
  EXPECT_EQ(run(kSecure, true), 0);
}

TEST(Security, AMissingIdentityIsNamed) {
  try {
    dds::Participant p(kSecure, as("nobody"));
    ADD_FAILURE() << "a participant without identity files was made";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("identities/nobody/cert.pem"), std::string::npos) << e.what();
  }
  try {
    dds::Participant p(231, as("situated"));
    ADD_FAILURE() << "domain 231 was secured";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("domain 231"), std::string::npos) << e.what();
  }
}
