// `situated view` over loopback DDS (domains 70-71): the reference Foxglove WebSocket client
// (@foxglove/ws-protocol, tools/view-check) receives and decodes what the test publishes and
// publishes a goal the test receives; bad clients (no subprotocol, too many, a malformed frame,
// a payload that is no Goal) are refused while the server keeps serving.
// The built-in page, loaded in headless Chromium (tools/view-check/page.js) during a lock-step
// wander, shows the services ready and the event count growing; its screenshot is kept in
// build/<preset>/test-runs/view_page/page.png.
// During a lock-step wander, the reference client decodes the ROS types (ros2msg), the map the
// view makes of the workspace and the transforms it makes of the true pose.
//   70 View.*   71 ViewBadClients.*   73 ViewPage.*   74 ViewSlowClient.*   75 ViewWander.*
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"
#include "support.hpp"

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_situated;
using situated::test::wait_for;
using situated::test::http_exchange;

namespace {

std::string unique_ns(const std::string& what) { return "/" + what + std::to_string(::getpid()); }

// The port `situated view --port 0` printed in its log, 0 until it has.
uint16_t printed_port(const fs::path& log) {
  std::smatch m;
  const std::string text = read_file(log);
  static const std::regex re("ws://127\\.0\\.0\\.1:([0-9]+)/");
  return std::regex_search(text, m, re) ? static_cast<uint16_t>(std::stoi(m[1])) : 0;
}

situated::launch::Process start_view(const fs::path& out, dds_domainid_t domain, const std::string& ns,
                                     std::vector<std::string> extra, uint16_t& port) {
  std::vector<std::string> args{"view", "--port", "0", "--domain", std::to_string(domain), "--duration", "120"};
  if (!ns.empty()) args.insert(args.end(), {"--namespace", ns});
  args.insert(args.end(), extra.begin(), extra.end());
  situated::launch::Process view = start_situated(out, "view.log", args);
  EXPECT_TRUE(wait_for([&] { return (port = printed_port(out / "view.log")) != 0; }, 20s)) << read_file(out / "view.log");
  return view;
}

situated::launch::Process start_check(const fs::path& out, const std::string& name, std::vector<std::string> args,
                                      const std::string& script_name = "check.js") {
  const fs::path script = fs::path(SITUATED_SOURCE_DIR) / "tools" / "view-check" / script_name;
  EXPECT_TRUE(fs::exists(script.parent_path() / "node_modules" / "@foxglove" / "ws-protocol"))
      << "tools/view-check has no node_modules: run deploy/install-deps.sh (npm ci there)";
  args.insert(args.begin(), {"node", script.string()});
  return situated::launch::Process(
      situated::launch::ProcessSpec{name, "/usr/bin/env", std::move(args), (out / (name + ".json")).string(), {}});
}

std::string upgrade_request(bool with_subprotocol) {
  return std::string("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                     "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n") +
         (with_subprotocol ? "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n" : "") + "\r\n";
}

// Reads until the peer closes (true) or 5 s pass (false).
bool closed_by_peer(int fd) {
  char buf[4096];
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < until) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) return true;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return true;
  }
  return false;
}

// A client's text frame (FIN, opcode 1, masked as clients must).
std::string client_text_frame(const std::string& text) {
  std::string f;
  f.push_back(static_cast<char>(0x81));
  if (text.size() < 126) {
    f.push_back(static_cast<char>(0x80 | text.size()));
  } else {
    f.push_back(static_cast<char>(0x80 | 126));
    f.push_back(static_cast<char>(text.size() >> 8));
    f.push_back(static_cast<char>(text.size() & 0xff));
  }
  const char mask[4] = {0x12, 0x34, 0x56, 0x78};
  f.append(mask, 4);
  for (size_t i = 0; i < text.size(); ++i) f.push_back(static_cast<char>(text[i] ^ mask[i % 4]));
  return f;
}

msgs::BranchEvent event_of(uint32_t i, const std::vector<float>& profile) {
  msgs::BranchEvent e{};
  e.header.stamp.sec = 300;
  e.header.stamp.nanosec = i;
  msgs::borrow(e.header.frame_id, "odom");
  e.seq = i;
  e.kind = i % 3 == 0 ? msgs::branch_event::kTerminal : msgs::branch_event::kBranch;
  e.decision = static_cast<uint8_t>(i % 2);
  e.travel_distance = 0.75f * static_cast<float>(i);
  msgs::borrow(e.profile, profile);
  return e;
}

// a == b, numbers compared as floats (a float32 field's JSON is its shortest decimal form in
// C++ and the exact double in JavaScript).
bool same_as_floats(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return a.get<float>() == b.get<float>();
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!same_as_floats(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items())
      if (!b.contains(k) || !same_as_floats(v, b.at(k))) return false;
    return true;
  }
  return a == b;
}

}  // namespace

TEST(View, BridgesTopicsToTheFoxgloveClientAndTakesItsGoal) {
  constexpr dds_domainid_t kDomain = 70;
  const fs::path out = out_dir("view");
  const std::string ns = unique_ns("view");
  uint16_t port = 0;
  situated::launch::Process view = start_view(out, kDomain, ns, {}, port);
  ASSERT_NE(port, 0);

  const dds::Participant participant(kDomain);
  std::optional<dds::Writer<msgs::BranchEvent>> events(
      topics::make_writer<msgs::BranchEvent>(participant, topics::kBranchEvent, false, ns));
  dds::Reader<msgs::Goal> goals(participant, dds::ros_topic_name(ns, topics::kGoal),
                                dds::QosProfile::reader_for(topics::qos(topics::kGoal, false)));
  ASSERT_TRUE(events->wait_for_matched(1, 20s));

  const json goal{{"id", 7}, {"active", true}, {"p", {0.25, 0.5, 0.75}}, {"source", "view test"}, {"context", json::array()}};
  situated::launch::Process check = start_check(
      out, "check", {"ws://127.0.0.1:" + std::to_string(port) + "/", "--topics", ns + "/branch_event", "--count", "5",
                     "--timeout", "60", "--goal", goal.dump(), "--goal-topic", ns + "/goal", "--until-gone",
                     ns + "/branch_event"});
  // Events for 5 s (the client subscribes once the channel is advertised and takes five), then
  // the writer goes, and with it the channel.
  std::map<uint32_t, json> published;
  const std::vector<float> profile{0.5f, 1.5f, 2.25f};
  std::vector<json> got_goals;
  for (uint32_t i = 0; check.running() && i < 1200; ++i) {
    if (i == 100) events.reset();
    if (events) {
      const msgs::BranchEvent e = event_of(i, profile);
      events->write(e);
      published[i] = json(e);
    }
    goals.take_each([&](const msgs::Goal& g, const dds_sample_info_t&) { got_goals.push_back(json(g)); });
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(check.wait(10s).value_or(-1), 0) << read_file(out / "check.json");
  const json j = json::parse(read_file(out / "check.json"));

  EXPECT_EQ(j.at("server").at("name"), "situated view");
  EXPECT_EQ(j.at("server").at("capabilities"), json::array({"clientPublish"}));
  const json& channel = j.at("channels").at(ns + "/branch_event");
  EXPECT_EQ(channel.at("schema_name"), "situated_msgs::msg::dds_::BranchEvent_");
  EXPECT_EQ(channel.at("schema_encoding"), "omgidl");
  EXPECT_EQ(channel.at("encoding"), "cdr");
  // Decoded with the advertised schema, every event is one published, in order, none lost.
  const json& received = j.at("received").at(ns + "/branch_event");
  ASSERT_GE(received.size(), 5u);
  for (size_t k = 0; k < received.size(); ++k) {
    const uint32_t seq = received[k].at("seq").get<uint32_t>();
    if (k > 0) {
      EXPECT_EQ(seq, received[k - 1].at("seq").get<uint32_t>() + 1);
    }
    ASSERT_TRUE(published.count(seq)) << received[k].dump();
    EXPECT_TRUE(same_as_floats(received[k], published.at(seq))) << received[k].dump() << "\n" << published.at(seq).dump();
  }
  // The client's goal reached DDS as it was sent.
  ASSERT_TRUE(wait_for([&] {
    goals.take_each([&](const msgs::Goal& g, const dds_sample_info_t&) { got_goals.push_back(json(g)); });
    return !got_goals.empty();
  }, 10s));
  const json& g = got_goals.back();
  EXPECT_EQ(g.at("id"), 7);
  EXPECT_EQ(g.at("active"), true);
  EXPECT_EQ(g.at("source"), "view test");
  EXPECT_TRUE(same_as_floats(g.at("p"), json({0.25, 0.5, 0.75}))) << g.dump();
  EXPECT_TRUE(j.at("statuses").empty()) << j.at("statuses").dump();
  // The channel went with its last writer.
  EXPECT_EQ(j.at("unadvertised"), json::array({ns + "/branch_event"})) << j.dump();
  EXPECT_EQ(view.stop(), 0);
}

TEST(ViewBadClients, AreRefusedWhileTheServerKeepsServing) {
  constexpr dds_domainid_t kDomain = 71;
  const fs::path out = out_dir("view_bad_clients");
  const std::string ns = unique_ns("viewbad");
  uint16_t port = 0;
  situated::launch::Process view = start_view(out, kDomain, ns, {"--max-clients", "1"}, port);
  ASSERT_NE(port, 0);

  const std::string page = http_exchange(port, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_NE(page.find("HTTP/1.1 200"), std::string::npos) << page;
  EXPECT_NE(http_exchange(port, "GET /nothing HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n").find("HTTP/1.1 404"), std::string::npos);
  // A WebSocket client must ask for the protocol.
  EXPECT_NE(http_exchange(port, upgrade_request(false)).find("HTTP/1.1 400"), std::string::npos);
  // One client at most: a second one is refused while the first is connected.
  int first = -1;
  ASSERT_NE(http_exchange(port, upgrade_request(true), &first).find("HTTP/1.1 101"), std::string::npos);
  EXPECT_NE(http_exchange(port, upgrade_request(true)).find("HTTP/1.1 503"), std::string::npos);
  // A malformed frame (unmasked, reserved opcode) ends that client's connection, and only that.
  const std::string garbage("\xff\xff\xff\xff\x00\x01", 6);
  (void)!::write(first, garbage.data(), garbage.size());
  EXPECT_TRUE(closed_by_peer(first));
  ::close(first);
  EXPECT_TRUE(wait_for([&] {
    int again = -1;
    const bool ok = http_exchange(port, upgrade_request(true), &again).find("HTTP/1.1 101") != std::string::npos;
    if (again >= 0) ::close(again);
    return ok;
  }, 10s));

  // A payload that is no Goal is refused with an error status and not published.
  const dds::Participant participant(kDomain);
  dds::Reader<msgs::Goal> goals(participant, dds::ros_topic_name(ns, topics::kGoal),
                                dds::QosProfile::reader_for(topics::qos(topics::kGoal, false)));
  situated::launch::Process check = start_check(
      out, "check", {"ws://127.0.0.1:" + std::to_string(port) + "/", "--timeout", "30", "--goal-raw", "00010000deadbeef",
                     "--goal-topic", ns + "/goal", "--goal-repeat", "1"});
  ASSERT_EQ(check.wait(40s).value_or(-1), 0) << read_file(out / "check.json");
  const json j = json::parse(read_file(out / "check.json"));
  ASSERT_EQ(j.at("published"), 1);
  ASSERT_FALSE(j.at("statuses").empty()) << j.dump();
  EXPECT_EQ(j.at("statuses")[0].at("level"), 2);
  EXPECT_NE(j.at("statuses")[0].at("message").get<std::string>().find("/goal"), std::string::npos);
  // A Goal that `situated goal` would not give (an empty p_d) is refused the same way.
  const json empty{{"id", 9}, {"active", true}, {"p", json::array()}, {"source", "view test"}, {"context", json::array()}};
  situated::launch::Process empty_check = start_check(
      out, "check_empty", {"ws://127.0.0.1:" + std::to_string(port) + "/", "--timeout", "30", "--goal", empty.dump(),
                           "--goal-topic", ns + "/goal", "--goal-repeat", "1", "--wait-status"});
  ASSERT_EQ(empty_check.wait(40s).value_or(-1), 0) << read_file(out / "check_empty.json");
  const json e = json::parse(read_file(out / "check_empty.json"));
  ASSERT_FALSE(e.at("statuses").empty()) << e.dump();
  EXPECT_EQ(e.at("statuses")[0].at("level"), 2);
  EXPECT_NE(e.at("statuses")[0].at("message").get<std::string>().find("p (the goal's sensory image) is empty"),
            std::string::npos) << e.dump();
  size_t taken = goals.take_each([](const msgs::Goal&, const dds_sample_info_t&) {});
  EXPECT_EQ(taken, 0u);
  EXPECT_EQ(view.stop(), 0);
}

TEST(ViewPage, ShowsTheServicesReadyAndTheEventsGrowing) {
  constexpr dds_domainid_t kDomain = 73;
  const fs::path out = out_dir("view_page");
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium is missing: run deploy/install-deps.sh";
  // A lock-step wander that outlasts the test (stopped by its PID at the end).
  situated::launch::Process wander = start_situated(
      out, "wander.log",
      {"experiment", "wander", "--workspace", "t-maze", "--domain", std::to_string(kDomain), "--events", "10000000",
       "--out", (out / "wander").string()});
  uint16_t port = 0;
  situated::launch::Process view = start_view(out, kDomain, "", {"--lockstep", "--workspace", "t-maze"}, port);
  ASSERT_NE(port, 0);
  const fs::path shot = out / "page.png";
  situated::launch::Process page = start_check(
      out, "page", {"http://127.0.0.1:" + std::to_string(port) + "/", "--screenshot", shot.string(), "--services", "3",
                    "--timeout", "60"},
      "page.js");
  ASSERT_EQ(page.wait(90s).value_or(-1), 0) << read_file(out / "page.json");
  const json j = json::parse(read_file(out / "page.json"));
  for (const char* service : {"world_simulator", "sensor_driver", "branch_detector"})
    EXPECT_EQ(j.at("services").value(service, ""), "ready") << service << ": " << j.dump();
  EXPECT_GT(j.at("events_first").get<int>(), 0);
  EXPECT_GT(j.at("events_later").get<int>(), j.at("events_first").get<int>());
  EXPECT_TRUE(j.at("map_drawn").get<bool>());
  EXPECT_GE(j.at("topics").get<int>(), 5);
  // A click asks the server for a goal there; without the run's sequence and graph it says why not.
  EXPECT_NE(j.at("goal_reply").get<std::string>().find("no goal: goals by point need"), std::string::npos) << j.dump();
  const std::string png = read_file(shot);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(view.stop(20s), 0);  // under the sanitizers on a loaded machine it may take over the default 5 s
  wander.stop();
}

TEST(ViewSlowClient, LosesItsOldestMessagesWhileTheOthersGetTheirs) {
  constexpr dds_domainid_t kDomain = 74;
  const fs::path out = out_dir("view_slow_client");
  const std::string ns = unique_ns("viewslow");
  uint16_t port = 0;
  situated::launch::Process view = start_view(out, kDomain, ns, {"--max-buffered", "1000000"}, port);
  ASSERT_NE(port, 0);
  const dds::Participant participant(kDomain);
  dds::Writer<msgs::BranchEvent> events = topics::make_writer<msgs::BranchEvent>(participant, topics::kBranchEvent, false, ns);
  ASSERT_TRUE(events.wait_for_matched(1, 20s));

  // A client that subscribes to the events and then never reads.
  int slow = -1;
  std::string seen = http_exchange(port, upgrade_request(true), &slow);
  ASSERT_NE(seen.find("HTTP/1.1 101"), std::string::npos) << seen;
  // It reads until the events' channel is advertised (the server's frames are not masked: the
  // advertise JSON is in the byte stream as it is), then never again.
  ASSERT_TRUE(wait_for([&] {
    char buf[4096];
    const ssize_t n = ::read(slow, buf, sizeof buf);
    if (n > 0) seen.append(buf, static_cast<size_t>(n));
    return seen.find(ns + "/branch_event") != std::string::npos;
  }, 20s, 1ms)) << seen;
  const uint32_t channel = 1 + static_cast<uint32_t>(std::distance(
      topics::all().begin(), std::find_if(topics::all().begin(), topics::all().end(),
                                          [](const topics::Info& i) { return i.name == topics::kBranchEvent; })));
  const std::string subscribe = json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", channel}}}}}.dump();
  const std::string frame = client_text_frame(subscribe);
  ASSERT_EQ(::write(slow, frame.data(), frame.size()), static_cast<ssize_t>(frame.size()));

  // Large events, fast: far more than the slow client's sockets and budget hold.
  const std::vector<float> profile(20000, 1.5f);  // 80 kB each
  situated::launch::Process check = start_check(
      out, "check", {"ws://127.0.0.1:" + std::to_string(port) + "/", "--topics", ns + "/branch_event", "--count", "300",
                     "--timeout", "60"});
  uint32_t i = 0;
  for (; check.running() && i < 4000; ++i) {
    events.write(event_of(i, profile));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(check.wait(10s).value_or(-1), 0) << read_file(out / "check.json");
  const json j = json::parse(read_file(out / "check.json"));
  const json& got = j.at("received").at(ns + "/branch_event");
  ASSERT_GE(got.size(), 300u);
  // In order and each once (a client that falls behind on a busy machine loses its oldest too).
  for (size_t k = 1; k < got.size(); ++k) EXPECT_GT(got[k].at("seq").get<uint32_t>(), got[k - 1].at("seq").get<uint32_t>());
  // 240 MB/s asked of a client that reads nothing: the view stays responsive and drops for it.
  EXPECT_NE(http_exchange(port, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n").find("HTTP/1.1 200"),
            std::string::npos);
  EXPECT_EQ(view.stop(), 0);
  ::close(slow);
  std::smatch m;
  const std::string log = read_file(out / "view.log");
  ASSERT_TRUE(std::regex_search(log, m, std::regex("([0-9]+) dropped for slow clients"))) << log;
  EXPECT_GT(std::stoul(m[1]), 0u) << log << " (" << i << " events published)";
}

TEST(ViewWander, FoxgloveGetsTheScanTheMapAndTheTransforms) {
  constexpr dds_domainid_t kDomain = 75;
  const fs::path out = out_dir("view_wander");
  situated::launch::Process wander = start_situated(
      out, "wander.log",
      {"experiment", "wander", "--workspace", "t-maze", "--domain", std::to_string(kDomain), "--events", "10000000",
       "--out", (out / "wander").string()});
  uint16_t port = 0;
  situated::launch::Process view = start_view(out, kDomain, "", {"--lockstep", "--workspace", "t-maze", "--sim-time"}, port);
  ASSERT_NE(port, 0);
  // `situated echo` beside it: the same events, decoded by the project and by Foxglove's decoder.
  situated::launch::Process echo = start_situated(
      out, "echo.jsonl", {"echo", "/branch_event", "--domain", std::to_string(kDomain), "--lockstep", "--count", "300"});
  situated::launch::Process check = start_check(
      out, "check", {"ws://127.0.0.1:" + std::to_string(port) + "/", "--topics",
                     "/scan,/ground_truth:2000,/map:1,/tf,/branch_event:30", "--count", "3", "--timeout", "60"});
  ASSERT_EQ(check.wait(90s).value_or(-1), 0) << read_file(out / "check.json");
  ASSERT_EQ(echo.wait(90s).value_or(-1), 0) << read_file(out / "echo.jsonl");
  const json j = json::parse(read_file(out / "check.json"));
  const json& ch = j.at("channels");
  EXPECT_EQ(ch.at("/scan").at("schema_name"), "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(ch.at("/scan").at("schema_encoding"), "ros2msg");
  EXPECT_EQ(ch.at("/ground_truth").at("schema_name"), "nav_msgs/msg/Odometry");
  EXPECT_EQ(ch.at("/map").at("schema_name"), "nav_msgs/msg/OccupancyGrid");
  EXPECT_EQ(ch.at("/tf").at("schema_name"), "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(ch.at("/branch_event").at("schema_encoding"), "omgidl");
  const json& r = j.at("received");
  // The scan, decoded as ROS 2 tools decode it.
  const json& scan = r.at("/scan").at(0);
  EXPECT_EQ(scan.at("header").at("frame_id"), "base_scan");
  EXPECT_FALSE(scan.at("ranges").empty());
  // The map: the workspace's grid, as /map.json has it, once per subscription (latched).
  const json grid = json::parse(
      [&] {
        const std::string reply = http_exchange(port, "GET /map.json HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
        return reply.substr(reply.find("\r\n\r\n") + 4);
      }());
  ASSERT_EQ(r.at("/map").size(), 1u) << "the map is sent once to a subscription";
  const json& map = r.at("/map").at(0);
  EXPECT_EQ(map.at("header").at("frame_id"), "map");
  EXPECT_EQ(map.at("info").at("width"), grid.at("width"));
  EXPECT_EQ(map.at("info").at("height"), grid.at("height"));
  EXPECT_EQ(map.at("data"), grid.at("data"));
  // The transforms: the true pose of the same moment as a /ground_truth message.
  for (const json& tf : r.at("/tf")) {
    ASSERT_EQ(tf.at("transforms").size(), 2u) << tf.dump();
    EXPECT_EQ(tf.at("transforms")[0].at("header").at("frame_id"), "map");
    EXPECT_EQ(tf.at("transforms")[0].at("child_frame_id"), "base_link");
    EXPECT_EQ(tf.at("transforms")[1].at("child_frame_id"), "base_scan");
  }
  std::map<std::pair<int64_t, int64_t>, json> truth_at;
  for (const json& m : r.at("/ground_truth")) truth_at[{m["header"]["stamp"]["sec"], m["header"]["stamp"]["nanosec"]}] = m;
  int matched = 0;
  for (const json& tf : r.at("/tf")) {
    const json& t = tf.at("transforms")[0];
    const auto it = truth_at.find({t["header"]["stamp"]["sec"], t["header"]["stamp"]["nanosec"]});
    if (it == truth_at.end()) continue;
    ++matched;
    EXPECT_EQ(t.at("transform").at("translation").at("x"), it->second.at("pose").at("pose").at("position").at("x"));
    EXPECT_EQ(t.at("transform").at("rotation").at("w"), it->second.at("pose").at("pose").at("orientation").at("w"));
  }
  EXPECT_GT(matched, 0) << "no /tf of the moment of a /ground_truth message received";
  std::map<int64_t, json> echoed;
  std::istringstream lines(read_file(out / "echo.jsonl"));
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') {
      json e = json::parse(line);
      for (const char* derived : {"kind_name", "decision_source_name"}) e.erase(derived);
      echoed[e.at("seq").get<int64_t>()] = e;
    }
  int compared = 0;
  for (const json& e : r.at("/branch_event")) {
    const auto it = echoed.find(e.at("seq").get<int64_t>());
    if (it == echoed.end()) continue;
    ++compared;
    EXPECT_TRUE(same_as_floats(e, it->second)) << e.dump() << "\n" << it->second.dump();
  }
  EXPECT_GT(compared, 0) << "no event both situated echo and the Foxglove client received";
  // --sim-time: the server's time is the simulated clock, and so are the messages' timestamps.
  EXPECT_NE(std::find(j.at("server").at("capabilities").begin(), j.at("server").at("capabilities").end(), "time"),
            j.at("server").at("capabilities").end());
  const json& times = j.at("times");
  ASSERT_FALSE(times.empty());
  for (size_t k = 1; k < times.size(); ++k) EXPECT_GE(times[k].get<double>(), times[k - 1].get<double>());
  const json& truth = r.at("/ground_truth");
  const json& stamps = j.at("stamps").at("/ground_truth");
  ASSERT_EQ(stamps.size(), truth.size());
  // (the simulated clock at forwarding, which lock-step, hundreds of times faster than the wall
  // clock, moves on by seconds meanwhile: the same clock as the header's, not the same instant)
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_LT(stamps[k].get<double>(), 1e13) << "not the simulated clock: " << stamps[k];
    if (k > 0) {
      EXPECT_GE(stamps[k].get<double>(), stamps[k - 1].get<double>()) << k;
    }
  }
  const double first = truth[0]["header"]["stamp"]["sec"].get<double>() * 1e9;
  EXPECT_NEAR(stamps[0].get<double>(), first, 3600e9) << "an hour of simulated time apart";
  EXPECT_EQ(view.stop(), 0);
  wander.stop();
}
