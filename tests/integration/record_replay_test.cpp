// `situated record` and `situated replay` over loopback DDS (domains 60-64): messages of three
// types are recorded to an MCAP file, replayed into readers and compared with the originals;
// the file is read by the reference MCAP library (@mcap/core, tools/mcap-check); truncated and
// corrupt files are refused with an error naming the file.
//   60 RecordReplay.*   61 RecordReplayBadInput.*, RecordCommand.*   62 McapCheck.*
//   63 RecordReplayTiming.*
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "situated/dds/dds.hpp"
#include "situated/mcap/mcap.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"
#include "support.hpp"

namespace dds = situated::dds;
namespace mcap = situated::mcap;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_situated;

namespace {

constexpr auto kMatchTimeout = 20s;
constexpr auto kExitTimeout = 60s;

std::string unique_ns(const std::string& what) { return "/" + what + std::to_string(::getpid()); }

// The JSON of each message published, per ROS topic, in order.
using Published = std::map<std::string, std::vector<json>>;

// Publishes, in this order, n LaserScans (lock-step QoS: reliable), n BranchEvents and 3
// Goals on namespace ns, interleaved, waiting for every reliable reader's acknowledgement;
// returns what was written. The recorder must have matched every writer before.
struct Publisher {
  dds::Writer<msgs::LaserScan> scan;
  dds::Writer<msgs::BranchEvent> event;
  dds::Writer<msgs::Goal> goal;

  Publisher(const dds::Participant& p, const std::string& ns)
      : scan(topics::make_writer<msgs::LaserScan>(p, topics::kScan, /*lockstep=*/true, ns)),
        event(topics::make_writer<msgs::BranchEvent>(p, topics::kBranchEvent, false, ns)),
        goal(topics::make_writer<msgs::Goal>(p, topics::kGoal, false, ns)) {}

  bool wait_for_readers() const {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(kMatchTimeout);
    return scan.wait_for_matched(1, ms) && event.wait_for_matched(1, ms) && goal.wait_for_matched(1, ms);
  }

  // spacing: pause between rounds (the recording's timing).
  Published publish(uint32_t n, std::chrono::milliseconds spacing = 0ms) {
    Published out;
    const std::string frame = "laser";
    for (uint32_t i = 0; i < n; ++i) {
      std::vector<float> ranges{1.0f + static_cast<float>(i), std::numeric_limits<float>::infinity(),
                                std::numeric_limits<float>::quiet_NaN(), 0.25f * static_cast<float>(i)};
      std::vector<float> intensities(i % 3, 7.5f);
      msgs::LaserScan s{};
      s.header.stamp.sec = 100 + static_cast<int32_t>(i);
      s.header.stamp.nanosec = 1000u * i;
      msgs::borrow(s.header.frame_id, frame);
      s.angle_min = -1.5f;
      s.angle_max = 1.5f;
      s.angle_increment = 0.01f * static_cast<float>(i + 1);
      s.range_max = 8.0f;
      msgs::borrow(s.ranges, ranges);
      msgs::borrow(s.intensities, intensities);
      scan.write(s);
      out["/scan"].push_back(json(s));

      const std::vector<float> profile{0.5f, 2.0f, static_cast<float>(i)};
      msgs::BranchEvent e{};
      e.header.stamp.sec = 200;
      e.header.stamp.nanosec = i;
      msgs::borrow(e.header.frame_id, "odom");
      e.seq = i;
      e.kind = msgs::branch_event::kBranch;
      e.decision = static_cast<uint8_t>(i % 2);
      e.travel_distance = 1.25f * static_cast<float>(i);
      msgs::borrow(e.profile, profile);
      event.write(e);
      out["/branch_event"].push_back(json(e));

      if (i % (n / 3 > 0 ? n / 3 : 1) == 0 && out["/goal"].size() < 3) {
        const std::vector<float> p{0.1f, 0.2f * static_cast<float>(i)};
        const std::string source = "event " + std::to_string(i);
        msgs::Goal g{};
        g.id = i + 1;
        g.active = true;
        msgs::borrow(g.p, p);
        msgs::borrow(g.source, source);
        goal.write(g);
        out["/goal"].push_back(json(g));
        goal.wait_for_acks(10s);  // keep-last 1: one at a time
      }
      if (spacing > 0ms) std::this_thread::sleep_for(spacing);
    }
    EXPECT_TRUE(scan.wait_for_acks(10s));
    EXPECT_TRUE(event.wait_for_acks(10s));
    EXPECT_TRUE(goal.wait_for_acks(10s));
    return out;
  }
};

// Reads the three topics on namespace ns as JSON, with the reader side of the topics' QoS.
struct Subscriber {
  dds::Reader<msgs::LaserScan> scan;
  dds::Reader<msgs::BranchEvent> event;
  dds::Reader<msgs::Goal> goal;
  Published got;
  std::map<std::string, std::vector<int64_t>> source_time_ns;  // when the writer wrote each

  template <class T>
  static dds::Reader<T> make(const dds::Participant& p, std::string_view name, bool lockstep,
                             const std::string& ns) {
    return dds::Reader<T>(p, dds::ros_topic_name(ns, name),
                          dds::QosProfile::reader_for(topics::qos(name, lockstep)));
  }
  Subscriber(const dds::Participant& p, const std::string& ns)
      : scan(make<msgs::LaserScan>(p, topics::kScan, true, ns)),
        event(make<msgs::BranchEvent>(p, topics::kBranchEvent, false, ns)),
        goal(make<msgs::Goal>(p, topics::kGoal, false, ns)) {}

  void take() {
    const auto keep = [this](const char* topic) {
      return [this, topic](const auto& sample, const dds_sample_info_t& info) {
        got[topic].push_back(json(sample));
        source_time_ns[topic].push_back(info.source_timestamp);
      };
    };
    scan.take_each(keep("/scan"));
    event.take_each(keep("/branch_event"));
    goal.take_each(keep("/goal"));
  }
  size_t total() const {
    size_t n = 0;
    for (const auto& [t, v] : got) n += v.size();
    return n;
  }
  // Takes until `n` messages arrived or the timeout passed.
  void take_until(size_t n, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (total() < n && std::chrono::steady_clock::now() < deadline) {
      take();
      std::this_thread::sleep_for(2ms);
    }
    take();
  }
};

size_t count(const Published& p) {
  size_t n = 0;
  for (const auto& [t, v] : p) n += v.size();
  return n;
}

// Records the three topics of ns into file while `publish` runs; returns what was published.
// The recorder runs until SIGTERM, which must close the file cleanly (exit 0).
template <class F>
Published record(const fs::path& out, const fs::path& file, dds_domainid_t domain, const std::string& ns,
                 F&& publish) {
  const dds::Participant participant(domain);
  Publisher pub(participant, ns);
  auto recorder = start_situated(out, "record.log",
                                 {"record", "-o", file.string(), "--domain", std::to_string(domain),
                                  "--namespace", ns, "--lockstep", "/scan", "/branch_event", "/goal"});
  EXPECT_TRUE(pub.wait_for_readers()) << read_file(out / "record.log");
  const Published published = publish(pub);
  // Every sample is acknowledged, so it is in the recorder's reader, which takes what it holds
  // before it closes the file on SIGTERM.
  EXPECT_EQ(recorder.stop(), 0) << read_file(out / "record.log");
  return published;
}

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// a == b, numbers compared as floats (the JSON of a float32 field is its shortest decimal form
// here and the exact double in JavaScript).
bool same_as_floats(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return a.get<float>() == b.get<float>();
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!same_as_floats(a[i], b[i])) return false;
    }
    return true;
  }
  if (a.is_object() && b.is_object()) {
    if (a.size() != b.size()) return false;
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k) || !same_as_floats(v, b.at(k))) return false;
    }
    return true;
  }
  return a == b;
}

// The message as it is on the wire: without the names that situated's JSON adds beside the
// IDL constants (msgs/json.cpp), which a reader of the CDR bytes does not have.
json wire_fields(json j) {
  for (const char* derived : {"status_name", "kind_name", "decision_source_name", "action_name", "shape_name",
                              "state_name"})
    j.erase(derived);
  return j;
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace

TEST(RecordReplay, ReplayedMessagesEqualTheOriginals) {
  constexpr dds_domainid_t kDomain = 60;
  constexpr uint32_t kRounds = 40;
  const fs::path out = out_dir("record_replay");
  const fs::path file = out / "run.mcap";
  const std::string ns = unique_ns("rr");
  const Published published =
      record(out, file, kDomain, ns, [](Publisher& p) { return p.publish(kRounds); });
  ASSERT_EQ(published.at("/scan").size(), kRounds);
  ASSERT_EQ(published.at("/goal").size(), 3u);

  // The file: one channel per topic with its full ROS name, every message.
  {
    mcap::Reader reader(file.string());
    ASSERT_TRUE(reader.statistics().has_value());
    EXPECT_EQ(reader.statistics()->message_count, count(published));
    std::map<std::string, uint64_t> per_topic;
    for (const auto& [id, ch] : reader.channels()) {
      EXPECT_EQ(ch.message_encoding, "cdr");
      // the standard ROS types as ros2msg (what ROS 2 tools read), the project's as omgidl
      EXPECT_EQ(reader.schemas().at(ch.schema_id).encoding,
                ch.topic == ns + "/scan" ? "ros2msg" : "omgidl") << ch.topic;
      per_topic[ch.topic] = reader.statistics()->channel_message_counts.count(id)
                                ? reader.statistics()->channel_message_counts.at(id)
                                : 0;
    }
    EXPECT_EQ(per_topic, (std::map<std::string, uint64_t>{{ns + "/scan", kRounds},
                                                          {ns + "/branch_event", kRounds},
                                                          {ns + "/goal", 3}}));
  }

  // Replay into another namespace, as fast as the readers take it.
  const std::string replay_ns = ns + "/replay";
  const dds::Participant participant(kDomain);
  Subscriber sub(participant, replay_ns);
  auto replay = start_situated(out, "replay.log",
                               {"replay", file.string(), "--domain", std::to_string(kDomain), "--namespace",
                                replay_ns, "--fast", "--lockstep", "--wait-readers", "1", "--wait-timeout", "20"});
  const std::optional<int> rc = replay.wait(kExitTimeout);
  ASSERT_TRUE(rc.has_value()) << read_file(out / "replay.log");
  EXPECT_EQ(*rc, 0) << read_file(out / "replay.log");
  sub.take_until(count(published), 10s);

  for (const auto& [topic, originals] : published) {
    SCOPED_TRACE(topic);
    const std::vector<json>& got = sub.got[topic];
    ASSERT_EQ(got.size(), originals.size()) << read_file(out / "replay.log");
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i], originals[i]) << "message " << i << " (in order, same content)";
    }
  }
}

TEST(RecordReplayBadInput, TruncatedOrCorruptFileIsRefusedNamingTheFileAndPublishesNothing) {
  constexpr dds_domainid_t kDomain = 61;
  const fs::path out = out_dir("record_replay_bad");
  const fs::path good = out / "good.mcap";
  const std::string ns = unique_ns("bad");
  const Published published = record(out, good, kDomain, ns, [](Publisher& p) { return p.publish(10); });
  ASSERT_EQ(count(published), 23u);
  const std::vector<uint8_t> bytes = read_bytes(good);

  // Truncated in the middle; corrupt (one byte of the first chunk's records flipped); no MCAP.
  const fs::path truncated = out / "truncated.mcap";
  write_bytes(truncated, {bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2)});
  const fs::path corrupt = out / "corrupt.mcap";
  std::vector<uint8_t> flipped = bytes;
  flipped[8 + 9 + 40 + 200] ^= 0x5a;  // past the header (~30 bytes), inside the first chunk
  write_bytes(corrupt, flipped);
  const fs::path foreign = out / "foreign.mcap";
  write_bytes(foreign, std::vector<uint8_t>(100, 'x'));
  const fs::path missing = out / "missing.mcap";

  const dds::Participant participant(kDomain);
  Subscriber sub(participant, ns);
  struct Case {
    fs::path file;
    std::string expected;  // in the error message
  };
  for (const Case& c : {Case{truncated, "truncated"}, Case{corrupt, "CRC mismatch"},
                        Case{foreign, "wrong magic"}, Case{missing, "cannot open"}}) {
    SCOPED_TRACE(c.file.string());
    const std::string log = c.file.filename().string() + ".log";
    auto replay = start_situated(out, log, {"replay", c.file.string(), "--domain", std::to_string(kDomain),
                                            "--fast", "--lockstep", "--wait-timeout", "0.5"});
    const std::optional<int> rc = replay.wait(kExitTimeout);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 1);
    const std::string err = read_file(out / log);
    EXPECT_NE(err.find(c.file.string()), std::string::npos) << err;
    EXPECT_NE(err.find(c.expected), std::string::npos) << err;
    if (c.file != missing) {
      EXPECT_NE(err.find("offset"), std::string::npos) << err;
    }
  }
  sub.take();
  EXPECT_EQ(sub.total(), 0u) << "a bad file publishes nothing";

  // The good file, for contrast, does reach the same readers: exactly its messages, so nothing a
  // bad file might have sent late is among them either.
  auto replay = start_situated(out, "good.log", {"replay", good.string(), "--domain", std::to_string(kDomain),
                                                 "--fast", "--lockstep", "--wait-timeout", "20"});
  ASSERT_EQ(replay.wait(kExitTimeout).value_or(-1), 0) << read_file(out / "good.log");
  sub.take_until(count(published), 10s);
  EXPECT_EQ(sub.total(), count(published));
}

// Channels this build cannot replay: an unregistered topic and a non-cdr one are skipped by
// name; a registered topic recorded with another type stops the replay before anything is sent.
TEST(RecordReplayBadInput, UnknownTopicsAreSkippedAndAnotherTypeIsRefused) {
  constexpr dds_domainid_t kDomain = 61;  // shared with the test above: this one publishes nothing
  const fs::path out = out_dir("record_replay_schema");
  const std::vector<uint8_t> payload{0, 1, 0, 0, 1, 2, 3, 4};
  auto write_file = [&](const fs::path& file, const std::vector<std::array<std::string, 3>>& channels) {
    mcap::Writer w(file.string());
    const uint16_t schema = w.add_schema("any", "omgidl", payload);
    for (const auto& [topic, encoding, type] : channels) {
      mcap::StringMap meta{{"ros_topic", topic}};
      if (!type.empty()) meta["dds_type"] = type;
      w.write(w.add_channel(schema, "rt" + topic, encoding, meta), 0, 1000, 1000, payload);
    }
    w.close();
  };
  const fs::path unknown = out / "unknown.mcap";
  write_file(unknown, {{"/no_such_topic", "cdr", ""}, {"/goal", "json", ""}});
  auto skip = start_situated(out, "unknown.log", {"replay", unknown.string(), "--domain", std::to_string(kDomain),
                                                  "--fast", "--wait-timeout", "0.5"});
  ASSERT_EQ(skip.wait(kExitTimeout).value_or(-1), 0) << read_file(out / "unknown.log");
  const std::string said = read_file(out / "unknown.log");
  EXPECT_NE(said.find("skipping channel 0 (rt/no_such_topic, encoding 'cdr'): not a registered topic"), std::string::npos) << said;
  EXPECT_NE(said.find("skipping channel 1 (rt/goal, encoding 'json')"), std::string::npos) << said;
  EXPECT_NE(said.find("nothing to replay (2 messages on 2 channels, none selected)"), std::string::npos) << said;

  const fs::path other = out / "other_type.mcap";
  write_file(other, {{"/goal", "cdr", "situated_msgs::msg::dds_::NotAGoal_"}});
  auto refuse = start_situated(out, "other.log", {"replay", other.string(), "--domain", std::to_string(kDomain),
                                                  "--fast", "--wait-timeout", "0.5"});
  EXPECT_EQ(refuse.wait(kExitTimeout).value_or(-1), 1);
  const std::string why = read_file(out / "other.log");
  EXPECT_NE(why.find("carries situated_msgs::msg::dds_::NotAGoal_, but /goal is situated_msgs::msg::dds_::Goal_ in this build"),
            std::string::npos) << why;
}

TEST(McapCheck, ReferenceReaderAgreesOnChannelsCountsAndBytes) {
  constexpr dds_domainid_t kDomain = 62;
  const fs::path out = out_dir("mcap_check");
  const fs::path file = out / "run.mcap";
  const std::string ns = unique_ns("check");
  const Published published = record(out, file, kDomain, ns, [](Publisher& p) { return p.publish(30); });

  // What situated_mcap reads: per topic, the message count, bytes and CRC-32 of the data.
  struct Expect {
    uint64_t messages = 0;
    uint64_t bytes = 0;
    uint32_t crc = 0;
    std::string schema;
  };
  std::map<std::string, Expect> expected;
  {
    mcap::Reader reader(file.string());
    mcap::Message m;
    while (reader.next(m)) {
      const mcap::Channel& ch = reader.channels().at(m.channel_id);
      Expect& e = expected[ch.topic];
      ++e.messages;
      e.bytes += m.data.size();
      e.crc = mcap::crc32(m.data, e.crc);
      e.schema = reader.schemas().at(ch.schema_id).name;
    }
  }
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(expected.at(ns + "/scan").messages, published.at("/scan").size());
  EXPECT_EQ(expected.at(ns + "/branch_event").messages, published.at("/branch_event").size());
  EXPECT_EQ(expected.at(ns + "/goal").messages, published.at("/goal").size());
  EXPECT_EQ(expected.at(ns + "/scan").schema, "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(expected.at(ns + "/branch_event").schema, "situated_msgs::msg::dds_::BranchEvent_");

  const fs::path script = fs::path(SITUATED_SOURCE_DIR) / "tools" / "mcap-check" / "check.js";
  ASSERT_TRUE(fs::exists(script.parent_path() / "node_modules" / "@mcap" / "core"))
      << "tools/mcap-check has no node_modules: run deploy/install-deps.sh (npm ci there)";
  situated::launch::Process check(situated::launch::ProcessSpec{
      "mcap-check", "/usr/bin/env", {"node", script.string(), file.string()}, (out / "check.json").string(), {}});
  ASSERT_EQ(check.wait(kExitTimeout).value_or(-1), 0) << read_file(out / "check.json");
  const json j = json::parse(read_file(out / "check.json"));
  EXPECT_EQ(j.at("library"), "situated record");
  for (const char* reader : {"indexed", "stream"}) {
    SCOPED_TRACE(reader);
    const json& r = j.at(reader);
    EXPECT_EQ(r.at("message_count"), count(published));
    ASSERT_EQ(r.at("channels").size(), expected.size()) << r.dump();
    for (const auto& [topic, e] : expected) {
      SCOPED_TRACE(topic);
      const json& c = r.at("channels").at(topic);
      EXPECT_EQ(c.at("messages"), e.messages);
      EXPECT_EQ(c.at("bytes"), e.bytes);
      EXPECT_EQ(c.at("crc32"), e.crc);
      EXPECT_EQ(c.at("schema_name"), e.schema);
      EXPECT_EQ(c.at("schema_encoding"), topic == ns + "/scan" ? "ros2msg" : "omgidl");
      EXPECT_EQ(c.at("message_encoding"), "cdr");
    }
  }
  // Foxglove's decoders read every message with the recorded schema, and the last
  // one of each topic is the one published.
  for (const auto& [topic, originals] : published) {
    SCOPED_TRACE(topic);
    const json& c = j.at("indexed").at("channels").at(ns + topic);
    EXPECT_EQ(c.at("decoded"), originals.size());
    EXPECT_TRUE(same_as_floats(c.at("last"), wire_fields(originals.back())))
        << "decoded: " << c.at("last").dump() << "\npublished: " << originals.back().dump();
  }
  EXPECT_EQ(j.at("indexed").at("statistics").at("message_count"), count(published));
}

TEST(RecordReplayTiming, RateScalesTheRecordedSpacing) {
  constexpr dds_domainid_t kDomain = 63;
  // 20 gaps: a 2 s recording, replayed in 1 s; a stall of the replaying process (a busy
  // machine) makes the messages due meanwhile go out in a burst, which must stay a minority
  // of the gaps for the median to show the rate.
  constexpr uint32_t kRounds = 21;
  constexpr auto kSpacing = 100ms;
  const fs::path out = out_dir("record_replay_timing");
  const fs::path file = out / "run.mcap";
  const std::string ns = unique_ns("timing");
  const Published published =
      record(out, file, kDomain, ns, [&](Publisher& p) { return p.publish(kRounds, kSpacing); });

  const dds::Participant participant(kDomain);
  Subscriber sub(participant, ns);
  auto replay = start_situated(out, "replay.log", {"replay", file.string(), "--domain", std::to_string(kDomain),
                                                   "--rate", "2", "--lockstep", "--wait-timeout", "20"});
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (sub.got["/branch_event"].size() < kRounds && std::chrono::steady_clock::now() < deadline) {
    sub.take();
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(replay.wait(kExitTimeout).value_or(-1), 0) << read_file(out / "replay.log");
  ASSERT_EQ(sub.got["/branch_event"].size(), kRounds);
  // The median gap between branch events as recorded (log times: 100 ms apart) and as
  // replayed (the source timestamps the replaying writer gave them), which should be half as
  // long. Medians, because single gaps stretch when the machine is busy.
  std::vector<double> recorded;
  {
    mcap::Reader reader(file.string());
    mcap::Message m;
    std::optional<uint64_t> last;
    while (reader.next(m)) {
      if (reader.channels().at(m.channel_id).topic != ns + "/branch_event") continue;
      if (last) recorded.push_back(static_cast<double>(m.log_time_ns - *last) * 1e-9);
      last = m.log_time_ns;
    }
  }
  std::vector<double> replayed;
  const std::vector<int64_t>& t = sub.source_time_ns["/branch_event"];
  for (size_t i = 1; i < t.size(); ++i) replayed.push_back(static_cast<double>(t[i] - t[i - 1]) * 1e-9);
  ASSERT_EQ(recorded.size(), kRounds - 1);
  ASSERT_EQ(replayed.size(), kRounds - 1);
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double recorded_gap = median(recorded);
  const double replayed_gap = median(replayed);
  std::cout << "median gap between branch events: recorded " << recorded_gap * 1e3
            << " ms, replayed at rate 2 " << replayed_gap * 1e3 << " ms\n";
  EXPECT_GT(recorded_gap, 0.09) << "published 100 ms apart";
  std::string gaps = "recorded gaps (ms):";
  for (double g : recorded) gaps += " " + std::to_string(g * 1e3);
  gaps += "\nreplayed gaps (ms):";
  for (double g : replayed) gaps += " " + std::to_string(g * 1e3);
  EXPECT_GT(replayed_gap, 0.7 * recorded_gap / 2) << gaps << '\n' << read_file(out / "replay.log");
  EXPECT_LT(replayed_gap, 1.3 * recorded_gap / 2) << gaps << '\n' << read_file(out / "replay.log");
}

TEST(RecordCommand, DurationEndsItWithAClosedFileAndAnUnknownTopicIsAUsageError) {
  constexpr dds_domainid_t kDomain = 61;
  const fs::path out = out_dir("record_command");
  const fs::path file = out / "quiet.mcap";
  const std::string ns = unique_ns("quiet");
  const auto started = std::chrono::steady_clock::now();
  auto recorder = start_situated(out, "record.log", {"record", "-o", file.string(), "--domain", std::to_string(kDomain),
                                                     "--namespace", ns, "--duration", "1", "/branch_event", "/goal"});
  ASSERT_EQ(recorder.wait(kExitTimeout).value_or(-1), 0) << read_file(out / "record.log");
  EXPECT_GE(std::chrono::steady_clock::now() - started, 1s);
  mcap::Reader reader(file.string());  // closed: footer, summary
  ASSERT_TRUE(reader.statistics().has_value());
  EXPECT_EQ(reader.statistics()->message_count, 0u);
  EXPECT_EQ(reader.channels().size(), 2u);
  EXPECT_NE(read_file(out / "record.log").find("file closed"), std::string::npos);

  auto bad = start_situated(out, "unknown.log", {"record", "-o", (out / "x.mcap").string(), "--domain",
                                                 std::to_string(kDomain), "/no_such_topic"});
  EXPECT_EQ(bad.wait(kExitTimeout).value_or(-1), 2);
  EXPECT_NE(read_file(out / "unknown.log").find("unknown topic '/no_such_topic'"), std::string::npos)
      << read_file(out / "unknown.log");
}
