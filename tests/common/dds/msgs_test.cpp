// Tests of situated_msgs: the topic registry, borrowing helpers, JSON and AnyTopicReader.
// DDS domain 11.
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <set>
#include <string>
#include <vector>

namespace dds = situated::dds;
namespace msgs = situated::msgs;
namespace topics = situated::msgs::topics;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::eventually;
using situated::test::unique_name;

namespace {
constexpr dds_domainid_t kDomain = 11;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();
}  // namespace

// ---- registry

TEST(MsgsTopics, RegistryHasEveryProjectTopicWithItsTypeAndQos) {
  struct Expected {
    std::string_view name;
    const dds_topic_descriptor_t* descriptor;
    topics::QosClass qos_class;
  };
  const std::vector<Expected> expected{
      {"/scan", &sensor_msgs_msg_dds__LaserScan__desc, topics::QosClass::Sensor},
      {"/cmd_vel", &geometry_msgs_msg_dds__Twist__desc, topics::QosClass::Sensor},
      {"/cmd_motion", &situated_msgs_msg_dds__MotionCommand__desc, topics::QosClass::Sensor},
      {"/odom", &nav_msgs_msg_dds__Odometry__desc, topics::QosClass::Sensor},
      {"/ground_truth", &nav_msgs_msg_dds__Odometry__desc, topics::QosClass::Sensor},
      {"/range_profile", &situated_msgs_msg_dds__RangeProfile__desc, topics::QosClass::Sensor},
      {"/branch_event", &situated_msgs_msg_dds__BranchEvent__desc, topics::QosClass::Event},
      {"/collision", &situated_msgs_msg_dds__Collision__desc, topics::QosClass::Event},
      {"/obstacles", &situated_msgs_msg_dds__Obstacle__desc, topics::QosClass::Event},
      {"/sensory_input", &situated_msgs_msg_dds__SensoryInput__desc, topics::QosClass::Event},
      {"/situation", &situated_msgs_msg_dds__Situation__desc, topics::QosClass::Event},
      {"/codebook", &situated_msgs_msg_dds__Codebook__desc, topics::QosClass::Latched},
      {"/model", &situated_msgs_msg_dds__Model__desc, topics::QosClass::Latched},
      {"/train_request", &situated_msgs_msg_dds__TrainRequest__desc, topics::QosClass::Latched},
      {"/situator_command", &situated_msgs_msg_dds__SituatorCommand__desc, topics::QosClass::Event},
      {"/detector_gate", &situated_msgs_msg_dds__DetectorGate__desc, topics::QosClass::Latched},
      {"/lookahead_request", &situated_msgs_msg_dds__LookaheadRequest__desc, topics::QosClass::Event},
      {"/lookahead_reply", &situated_msgs_msg_dds__LookaheadReply__desc, topics::QosClass::Event},
      {"/plan", &situated_msgs_msg_dds__Plan__desc, topics::QosClass::Latched},
      {"/health", &situated_msgs_msg_dds__Health__desc, topics::QosClass::Latched},
      {"/goal", &situated_msgs_msg_dds__Goal__desc, topics::QosClass::Latched},
  };
  ASSERT_EQ(topics::all().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const topics::Info& info = topics::all()[i];
    EXPECT_EQ(info.name, expected[i].name);
    EXPECT_EQ(info.descriptor, expected[i].descriptor) << info.name;
    EXPECT_EQ(info.type_name, std::string_view(expected[i].descriptor->m_typename));
    EXPECT_EQ(info.qos_class, expected[i].qos_class) << info.name;
  }
  EXPECT_EQ(topics::kScan, "/scan");
  EXPECT_EQ(topics::kBranchEvent, "/branch_event");
  EXPECT_EQ(topics::get(topics::kScan).type_name, "sensor_msgs::msg::dds_::LaserScan_");

  EXPECT_EQ(topics::qos(topics::kScan, false), dds::QosProfile::sensor(false));
  EXPECT_EQ(topics::qos(topics::kScan, true), dds::QosProfile::sensor(true));
  EXPECT_EQ(topics::qos(topics::kCmdVel, false).reliability, dds::Reliability::BestEffort);
  EXPECT_EQ(topics::qos(topics::kBranchEvent, false), dds::QosProfile::event());
  EXPECT_EQ(topics::qos(topics::kBranchEvent, true), dds::QosProfile::event());
  EXPECT_EQ(topics::qos(topics::kObstacles, false), dds::QosProfile::event());
  EXPECT_EQ(topics::Spec<msgs::BranchEvent>({"/plan", topics::QosClass::Latched, 4}).qos(false),
            dds::QosProfile::latched(4));
}

TEST(MsgsTopics, LookupIsSlashInsensitiveAndUnknownTopicsListTheKnownOnes) {
  ASSERT_TRUE(topics::find("scan").has_value());
  EXPECT_EQ(topics::find("scan")->name, "/scan");
  EXPECT_EQ(topics::find("/scan/")->name, "/scan");
  EXPECT_EQ(topics::canonical_name("//branch_event/"), "/branch_event");
  EXPECT_FALSE(topics::find("/nope").has_value());
  try {
    topics::get("/nope");
    FAIL() << "get(/nope) did not throw";
  } catch (const topics::UnknownTopic& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown topic '/nope'"), std::string::npos) << what;
    for (const topics::Info& info : topics::all()) {
      EXPECT_NE(what.find(std::string(info.name)), std::string::npos) << what;
    }
  }
  EXPECT_EQ(topics::known_names(),
            "/scan, /cmd_vel, /cmd_motion, /odom, /ground_truth, /range_profile, /branch_event, /collision, "
            "/obstacles, /sensory_input, /situation, /codebook, /model, /train_request, /situator_command, "
            "/detector_gate, /lookahead_request, /lookahead_reply, /plan, /health, /goal");
}

TEST(MsgsTopics, TypedEndpointsUseTheRegistry) {
  dds::Participant pp(kDomain);
  const std::string ns = "/" + unique_name("typed");
  auto writer = topics::make_writer<msgs::BranchEvent>(pp, topics::kBranchEvent, false, ns);
  EXPECT_EQ(writer.topic_name(), "rt" + ns + "/branch_event");
  auto reader = topics::make_reader<msgs::BranchEvent>(pp, "branch_event", false, ns);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  EXPECT_THROW(topics::make_writer<msgs::LaserScan>(pp, topics::kBranchEvent, false, ns),
               std::invalid_argument);
  EXPECT_THROW(topics::make_reader<msgs::LaserScan>(pp, "/nope", false, ns), topics::UnknownTopic);
}

// ---- borrowing

TEST(MsgsBorrow, SequencesAndStringsPointIntoCallerMemory) {
  msgs::RangeProfile p{};
  const std::vector<float> ranges{1.0f, 2.0f, 3.0f};
  std::array<int32_t, 2> maxima{4, 7};
  const std::string frame = "base_link";
  msgs::borrow(p.ranges, ranges);
  msgs::borrow(p.maxima, maxima);
  msgs::borrow(p.header.frame_id, frame);
  EXPECT_EQ(p.ranges._buffer, ranges.data());
  EXPECT_EQ(p.ranges._length, 3u);
  EXPECT_EQ(p.ranges._maximum, 3u);
  EXPECT_FALSE(p.ranges._release);
  EXPECT_EQ(p.maxima._buffer, maxima.data());
  EXPECT_EQ(p.maxima._length, 2u);
  EXPECT_EQ(p.header.frame_id, frame.c_str());
  EXPECT_EQ(msgs::to_vector(p.ranges), ranges);
  EXPECT_EQ(msgs::as_span(p.maxima)[1], 7);
  EXPECT_EQ(msgs::as_string_view(p.header.frame_id), "base_link");

  const std::vector<float> empty;
  msgs::borrow(p.profile, empty);
  EXPECT_EQ(p.profile._buffer, nullptr);
  EXPECT_EQ(p.profile._length, 0u);
  EXPECT_TRUE(msgs::as_span(p.profile).empty());
  char* unset = nullptr;
  EXPECT_EQ(msgs::as_string_view(unset), "");
  msgs::borrow(unset, "literal");
  EXPECT_STREQ(unset, "literal");
}

// ---- JSON

TEST(MsgsJson, BranchEventWithNaN) {
  msgs::BranchEvent e{};
  e.header.stamp.sec = 12;
  e.header.stamp.nanosec = 345u;
  const std::string frame = "odom";
  msgs::borrow(e.header.frame_id, frame);
  e.seq = 4;
  e.kind = msgs::branch_event::kTerminal;
  e.decision = 1;
  e.decision_source = msgs::branch_event::kSourceNone;
  e.travel_distance = 2.5f;
  const std::vector<float> profile{0.1f, kNaN, kInf, -kInf, 1.5f};
  msgs::borrow(e.profile, profile);

  const json j = e;
  EXPECT_EQ(j["header"]["stamp"]["sec"], 12);
  EXPECT_EQ(j["header"]["stamp"]["nanosec"], 345);
  EXPECT_EQ(j["header"]["frame_id"], "odom");
  EXPECT_EQ(j["seq"], 4);
  EXPECT_EQ(j["kind"], 1);
  EXPECT_TRUE(j["kind"].is_number_unsigned()) << "uint8 is a number, not a character";
  EXPECT_EQ(j["decision"], 1);
  EXPECT_EQ(j["decision_source"], 2);
  EXPECT_EQ(j["kind_name"], "terminal") << "the constant's name beside its number";
  EXPECT_EQ(j["decision_source_name"], "none");
  EXPECT_EQ(j["travel_distance"], 2.5);
  ASSERT_TRUE(j["profile"].is_array());
  ASSERT_EQ(j["profile"].size(), 5u);
  EXPECT_EQ(j["profile"][0].get<double>(), 0.1) << "shortest form of 0.1f";
  EXPECT_TRUE(j["profile"][1].is_null());
  EXPECT_TRUE(j["profile"][2].is_null());
  EXPECT_TRUE(j["profile"][3].is_null());
  EXPECT_EQ(j["profile"][4], 1.5);
  EXPECT_EQ(j.size(), 10u);
  EXPECT_EQ(j.dump(),
            R"({"awaiting_plan":false,"decision":1,"decision_source":2,"decision_source_name":"none",)"
            R"("header":{"frame_id":"odom","stamp":{"nanosec":345,"sec":12}},)"
            R"("kind":1,"kind_name":"terminal","profile":[0.1,null,null,null,1.5],"seq":4,"travel_distance":2.5})");
}

TEST(MsgsJson, LaserScanWithNaNAndNullStrings) {
  msgs::LaserScan s{};
  s.header.stamp.sec = -1;
  s.angle_min = -1.5f;
  s.angle_max = 1.5f;
  s.angle_increment = 0.01f;
  s.time_increment = 0.0f;
  s.scan_time = 0.1f;
  s.range_min = 0.05f;
  s.range_max = kNaN;
  const std::vector<float> ranges{kNaN, 0.25f, kInf};
  msgs::borrow(s.ranges, ranges);
  // intensities left empty, frame_id left null

  const json j = s;
  EXPECT_EQ(j["header"]["frame_id"], "");
  EXPECT_EQ(j["header"]["stamp"]["sec"], -1);
  for (const char* field : {"angle_min", "angle_max", "angle_increment", "time_increment",
                            "scan_time", "range_min", "range_max", "ranges", "intensities"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_EQ(j["angle_increment"].get<double>(), 0.01);
  EXPECT_EQ(j["scan_time"].get<double>(), 0.1);
  EXPECT_TRUE(j["range_max"].is_null());
  EXPECT_EQ(j["ranges"], json::parse("[null, 0.25, null]"));
  EXPECT_EQ(j["intensities"], json::array());
  EXPECT_NE(j.dump().find(R"("ranges":[null,0.25,null])"), std::string::npos) << j.dump();
}

TEST(MsgsJson, OdometryTwistCollisionObstacleRangeProfile) {
  msgs::Odometry o{};
  o.pose.pose.position.x = 1.0;
  o.pose.pose.orientation.w = 1.0;
  o.pose.covariance[35] = 0.5;
  o.twist.twist.linear.x = 0.3;
  o.twist.twist.angular.z = std::nan("");
  msgs::borrow(o.child_frame_id, "base_link");
  const json jo = o;
  EXPECT_EQ(jo["child_frame_id"], "base_link");
  EXPECT_EQ(jo["pose"]["pose"]["position"]["x"], 1.0);
  EXPECT_EQ(jo["pose"]["pose"]["orientation"]["w"], 1.0);
  ASSERT_EQ(jo["pose"]["covariance"].size(), 36u);
  EXPECT_EQ(jo["pose"]["covariance"][35], 0.5);
  EXPECT_EQ(jo["twist"]["covariance"].size(), 36u);
  EXPECT_EQ(jo["twist"]["twist"]["linear"]["x"], 0.3);
  EXPECT_TRUE(jo["twist"]["twist"]["angular"]["z"].is_null());

  msgs::Twist t{};
  t.linear.x = 0.2;
  t.angular.z = -0.4;
  EXPECT_EQ(json(t), json::parse(R"({"linear":{"x":0.2,"y":0.0,"z":0.0},"angular":{"x":0.0,"y":0.0,"z":-0.4}})"));

  msgs::Collision c{};
  c.count = 3;
  c.x = 1.25;
  c.y = -2.0;
  const json jc = c;
  EXPECT_EQ(jc["count"], 3);
  EXPECT_EQ(jc["x"], 1.25);
  EXPECT_EQ(jc["y"], -2.0);

  msgs::Obstacle ob{};
  ob.id = 9;
  ob.action = msgs::obstacle::kRemove;
  ob.shape = msgs::obstacle::kBox;
  ob.size_x = 0.5;
  ob.yaw = 0.25;
  const json job = ob;
  EXPECT_EQ(job["id"], 9);
  EXPECT_EQ(job["action"], 1);
  EXPECT_EQ(job["action_name"], "remove");
  EXPECT_EQ(job["shape"], 1);
  EXPECT_EQ(job["shape_name"], "box");
  EXPECT_EQ(job["size_x"], 0.5);
  EXPECT_EQ(job["yaw"], 0.25);
  for (const char* field : {"header", "x", "y", "radius", "size_y"}) EXPECT_TRUE(job.contains(field));

  msgs::RangeProfile rp{};
  const std::vector<int32_t> maxima{2, 5};
  msgs::borrow(rp.maxima, maxima);
  const json jrp = rp;
  EXPECT_EQ(jrp["maxima"], json::parse("[2, 5]"));
  EXPECT_EQ(jrp["ranges"], json::array());
  EXPECT_EQ(jrp["profile"], json::array());
}

TEST(MsgsJson, EveryRegisteredTypeConverts) {
  std::set<std::string> seen;
  topics::for_each([&](const auto& spec) {
    using T = typename std::remove_cvref_t<decltype(spec)>::type;
    const T zero{};
    const json j = zero;
    EXPECT_TRUE(j.is_object()) << spec.name;
    if constexpr (!std::is_same_v<T, msgs::Twist>) {
      EXPECT_EQ(j["header"]["frame_id"], "") << spec.name;
    }
    seen.insert(std::string(spec.name));
  });
  EXPECT_EQ(seen.size(), topics::all().size());
}

// ---- AnyTopicReader

TEST(MsgsAnyTopicReader, DeliversJsonOfTheRegisteredType) {
  dds::Participant pp(kDomain);
  const std::string ns = "/" + unique_name("any");
  auto writer = topics::make_writer<msgs::Collision>(pp, topics::kCollision, false, ns);
  msgs::AnyTopicReader reader(pp, "collision", ns);
  EXPECT_EQ(reader.ros_name(), "/collision");
  EXPECT_EQ(reader.dds_name(), "rt" + ns + "/collision");
  EXPECT_EQ(reader.type_name(), "situated_msgs::msg::dds_::Collision_");
  EXPECT_EQ(reader.qos(), dds::QosProfile::reader_for(dds::QosProfile::event()));
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));

  dds::WaitSet waitset(pp);
  reader.attach_to(waitset);
  for (uint32_t i = 1; i <= 3; ++i) {
    msgs::Collision c{};
    msgs::borrow(c.header.frame_id, "map");
    c.count = i;
    c.x = 0.5 * i;
    writer.write(c);
  }
  std::vector<json> got;
  ASSERT_TRUE(eventually([&] {
    waitset.wait(100ms);
    reader.take_each([&](const json& j, const dds_sample_info_t& info) {
      EXPECT_TRUE(info.valid_data);
      got.push_back(j);
    });
    return got.size() >= 3;
  }));
  ASSERT_EQ(got.size(), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i]["count"], i + 1);
    EXPECT_EQ(got[i]["x"], 0.5 * (i + 1));
    EXPECT_EQ(got[i]["header"]["frame_id"], "map");
  }
}

TEST(MsgsAnyTopicReader, LatchedHistoryAndBestEffortSensors) {
  // A sensor topic (best-effort writer in real time): the generic reader must match it.
  dds::Participant pp(kDomain);
  const std::string ns = "/" + unique_name("sensor");
  auto writer = topics::make_writer<msgs::LaserScan>(pp, topics::kScan, /*lockstep=*/false, ns);
  msgs::AnyTopicReader reader(pp, topics::kScan, ns, /*lockstep=*/false);
  EXPECT_EQ(reader.qos().reliability, dds::Reliability::BestEffort);
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  msgs::LaserScan s{};
  msgs::borrow(s.header.frame_id, "laser");
  s.range_max = 12.0f;
  writer.write(s);
  json got;
  ASSERT_TRUE(eventually([&] {
    return reader.take_each([&](const json& j, const dds_sample_info_t&) { got = j; }) > 0;
  }));
  EXPECT_EQ(got["range_max"], 12.0);
  EXPECT_EQ(got["header"]["frame_id"], "laser");

  // Explicit reader QoS: a transient-local reader created after the writes gets the history.
  const std::string latched_ns = "/" + unique_name("latched");
  dds::Writer<msgs::Obstacle> latched(pp, dds::ros_topic_name(latched_ns, topics::kObstacles),
                                      dds::QosProfile::latched(2));
  for (uint32_t id = 1; id <= 3; ++id) {
    msgs::Obstacle o{};
    msgs::borrow(o.header.frame_id, "map");
    o.id = id;
    latched.write(o);
  }
  msgs::AnyTopicReader late(pp, topics::kObstacles, latched_ns,
                            dds::QosProfile::reader_for(dds::QosProfile::latched(2)));
  std::vector<uint32_t> ids;
  ASSERT_TRUE(eventually([&] {
    late.take_each([&](const json& j, const dds_sample_info_t&) { ids.push_back(j["id"]); });
    return ids.size() >= 2;
  }));
  EXPECT_EQ(ids, (std::vector<uint32_t>{2, 3}));
}

TEST(MsgsAnyTopicReader, UnknownTopicThrowsListingTheKnownOnes) {
  dds::Participant pp(kDomain);
  try {
    msgs::AnyTopicReader reader(pp, "/not_a_topic");
    FAIL() << "AnyTopicReader accepted an unknown topic";
  } catch (const topics::UnknownTopic& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'/not_a_topic'"), std::string::npos) << what;
    EXPECT_NE(what.find("/branch_event"), std::string::npos) << what;
    EXPECT_NE(what.find("/scan"), std::string::npos) << what;
  }
}

TEST(MsgsJson, ConstantsCarryTheirNames) {
  msgs::Plan plan{};
  const std::pair<uint8_t, const char*> statuses[] = {{msgs::plan_status::kNew, "new"},
                                                      {msgs::plan_status::kContinue, "continue"},
                                                      {msgs::plan_status::kNone, "none"},
                                                      {msgs::plan_status::kDone, "done"},
                                                      {9, "unknown"}};
  for (const auto& [status, name] : statuses) {
    plan.status = status;
    const json j = plan;
    EXPECT_EQ(j["status"], status);
    EXPECT_EQ(j["status_name"], name);
  }
  msgs::SituatorCommand c{};
  c.action = msgs::situator_command::kReset;
  c.from_seq = 42;
  const json jc = c;
  EXPECT_EQ(jc["action_name"], "reset");
  EXPECT_EQ(jc["from_seq"], 42);
  msgs::Obstacle ob{};
  ob.action = msgs::obstacle::kClear;
  ob.shape = 7;
  const json job = ob;
  EXPECT_EQ(job["action_name"], "clear");
  EXPECT_EQ(job["shape_name"], "unknown");
}
