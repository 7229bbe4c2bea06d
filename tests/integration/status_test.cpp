// Health over loopback DDS (domain 47): every service publishes its state on /health and a
// heartbeat; `situated status` shows one line per service with the word `ready`, `lost` for one
// whose heartbeat stopped while it listened (a hung process), and nothing for one that is gone.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_service;

namespace {
struct Status {
  int rc;
  std::string out;
};
Status status(const std::filesystem::path& dir, const std::string& name) {
  auto p = situated::test::start_situated(dir, name + ".txt", {"status", "--domain", "47", "--wait", "1.5"});
  const std::optional<int> rc = p.wait(30s);
  return {rc.value_or(-1), read_file(dir / (name + ".txt"))};
}
std::string line_of(const std::string& text, const std::string& name) {
  const size_t at = text.find(name);
  return at == std::string::npos ? "" : text.substr(at, text.find('\n', at) - at);
}
}  // namespace

TEST(Health, StatusShowsReadyServicesAndLosesKilledOnes) {
  const auto out = out_dir("status");
  auto sim = start_service("world_simulator", out, {"--domain", "47", "--workspace", "t-maze"});
  auto drv = start_service("sensor_driver", out, {"--domain", "47"});
  Status s;
  for (int i = 0; i < 10; ++i) {  // until both have come up
    s = status(out, "up");
    if (s.rc == 0 && s.out.find("sensor_driver") != std::string::npos && s.out.find("world_simulator") != std::string::npos) break;
  }
  ASSERT_EQ(s.rc, 0) << s.out;
  for (const char* name : {"world_simulator", "sensor_driver"}) {
    const size_t line = s.out.find(name);
    ASSERT_NE(line, std::string::npos) << s.out;
    EXPECT_NE(s.out.substr(line, s.out.find('\n', line) - line).find("ready"), std::string::npos) << s.out;
  }
  EXPECT_NE(s.out.find(std::to_string(sim.pid())), std::string::npos) << "the PID is shown";

  // Hung (SIGSTOP) while status listens: its heartbeat stops, status calls it lost. The driver
  // is stopped only once the watcher (--follow) has heard it: a new participant's discovery can
  // take seconds on a loaded machine, and a service never heard is not listed at all.
  {
    auto watcher = situated::test::start_situated(out, "hung.txt", {"status", "--domain", "47", "--wait", "12", "--follow"});
    const auto heard_until = std::chrono::steady_clock::now() + 8s;
    while (read_file(out / "hung.txt").find("sensor_driver ready") == std::string::npos &&
           std::chrono::steady_clock::now() < heard_until)
      std::this_thread::sleep_for(100ms);
    ASSERT_NE(read_file(out / "hung.txt").find("sensor_driver ready"), std::string::npos) << read_file(out / "hung.txt");
    ASSERT_EQ(::kill(drv.pid(), SIGSTOP), 0);
    const std::optional<int> rc = watcher.wait(30s);
    ASSERT_EQ(::kill(drv.pid(), SIGCONT), 0);
    s = {rc.value_or(-1), read_file(out / "hung.txt")};
  }
  EXPECT_EQ(s.rc, 3) << s.out;
  const std::string table = s.out.substr(std::min(s.out.find("SERVICE"), s.out.size()));
  EXPECT_NE(table, "") << "the table follows the followed lines: " << s.out;
  EXPECT_NE(line_of(table, "sensor_driver").find("lost"), std::string::npos) << s.out;
  EXPECT_NE(line_of(table, "world_simulator").find("ready"), std::string::npos) << s.out;

  // Killed: gone, so a fresh status does not list it.
  ASSERT_EQ(::kill(drv.pid(), SIGKILL), 0);
  drv.wait(5s);
  s = status(out, "killed");
  EXPECT_EQ(s.rc, 0) << s.out;
  EXPECT_EQ(line_of(s.out, "sensor_driver"), "") << s.out;

  EXPECT_EQ(sim.stop(), 0);
  EXPECT_NE(read_file(out / "world_simulator.log").find("ready: real time"), std::string::npos);
}

// Services started by a situated launcher end with it, even when it is killed (domain 49).
TEST(Launch, ServicesEndWithTheProcessThatStartedThem) {
  const auto out = out_dir("orphans");
  situated::launch::Process tool = situated::test::start_situated(
      out, "tool.log",
      {"experiment", "wander", "--workspace", "t-maze", "--events", "1000000", "--realtime", "--domain", "49",
       "--out", (out / "wander").string(), "--no-plot"});
  std::vector<pid_t> pids;
  for (int i = 0; i < 20 && pids.size() < 3; ++i) {
    situated::launch::Process st =
        situated::test::start_situated(out, "status.txt", {"status", "--domain", "49", "--wait", "1.5"});
    st.wait(30s);
    const std::string text = read_file(out / "status.txt");
    pids.clear();
    for (const char* name : {"world_simulator", "sensor_driver", "branch_detector"}) {
      const std::string line = line_of(text, name);
      if (line.find("ready") == std::string::npos) continue;
      pids.push_back(static_cast<pid_t>(std::stol(line.substr(line.find("ready") + 5))));
    }
  }
  ASSERT_EQ(pids.size(), 3u) << read_file(out / "status.txt");
  ASSERT_EQ(::kill(tool.pid(), SIGKILL), 0);
  tool.wait(5s);
  const auto until = std::chrono::steady_clock::now() + 15s;
  bool gone = false;
  while (!gone && std::chrono::steady_clock::now() < until) {
    gone = true;
    for (pid_t p : pids) gone = gone && ::kill(p, 0) != 0;
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(gone) << "a service outlived its launcher";
}

// Two services with the same PID on the same host (each pid 1 of a PID namespace of its own, as
// in containers) are two lines of `situated status`, each ready (domain 53): a service is known
// by the instance it names on /health, not by (host, pid).
TEST(Health, ServicesWithTheSamePidAndHostAreListedApart) {
  const auto out = out_dir("status_same_pid");
  if (situated::launch::Process probe({"unshare", "/usr/bin/unshare", {"--pid", "--fork", "--kill-child", "--", "true"},
                                       (out / "probe.log").string(), {}});
      probe.wait(10s).value_or(-1) != 0)
    GTEST_FAIL() << "unshare --pid (root) is needed to give two services one PID: " << read_file(out / "probe.log");
  auto in_own_pid_namespace = [&](const std::string& name, std::vector<std::string> args) {
    std::vector<std::string> all{"--pid", "--fork", "--kill-child", "--", situated::launch::find_binary(name), "--domain", "53"};
    all.insert(all.end(), args.begin(), args.end());
    // SITUATED_PARENT_PID empty: the parent outside the namespace is pid 0 to the service.
    return situated::launch::Process({name, "/usr/bin/unshare", all, (out / (name + ".log")).string(), {"SITUATED_PARENT_PID="}});
  };
  auto sim = in_own_pid_namespace("world_simulator", {"--workspace", "t-maze"});
  auto drv = in_own_pid_namespace("sensor_driver", {});
  std::string text;
  int rc = -1;
  for (int i = 0; i < 10; ++i) {
    auto p = situated::test::start_situated(out, "status.txt", {"status", "--domain", "53", "--wait", "2"});
    rc = p.wait(30s).value_or(-1);
    text = read_file(out / "status.txt");
    if (rc == 0 && !line_of(text, "world_simulator").empty() && !line_of(text, "sensor_driver").empty()) break;
  }
  ASSERT_EQ(rc, 0) << text;
  for (const char* name : {"world_simulator", "sensor_driver"}) {
    const std::string line = line_of(text, name);
    ASSERT_NE(line, "") << text;
    EXPECT_NE(line.find("ready"), std::string::npos) << text;
    EXPECT_NE(line.find(" 1  "), std::string::npos) << "pid 1 in its namespace: " << text;
  }
  // --service: only the one named, ready (a container's health check).
  auto one = situated::test::start_situated(out, "one.txt", {"status", "--domain", "53", "--service", "sensor_driver"});
  EXPECT_EQ(one.wait(30s).value_or(-1), 0) << read_file(out / "one.txt");
  EXPECT_EQ(line_of(read_file(out / "one.txt"), "world_simulator"), "") << read_file(out / "one.txt");
  auto bad = situated::test::start_situated(out, "bad.txt", {"status", "--domain", "53", "--service", "sensor_drvier"});
  EXPECT_NE(bad.wait(30s).value_or(0), 0);
  EXPECT_NE(read_file(out / "bad.txt").find("--service: 'sensor_drvier' is not a service"), std::string::npos)
      << read_file(out / "bad.txt");
  auto absent = situated::test::start_situated(out, "absent.txt", {"status", "--domain", "53", "--service", "situator", "--wait", "2"});
  EXPECT_EQ(absent.wait(30s).value_or(-1), 1) << read_file(out / "absent.txt");
  drv.stop();  // unshare's status (SIGTERM); --kill-child ends the service with it
  sim.stop();
}
