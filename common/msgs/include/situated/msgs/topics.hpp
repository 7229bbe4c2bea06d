#pragma once
// The project's topic registry: for each ROS topic name, its message type and writer-side QoS.
//
//   auto scan_writer = topics::make_writer<msgs::LaserScan>(participant, topics::kScan, lockstep);
//   auto qos = topics::qos(topics::kScan, lockstep);   // QosProfile of the writers
//
// To add a topic: a name constant below and one line in kRegistry (and, for a new type, its
// alias + SITUATED_DDS_TYPE in types.hpp and a to_json overload in json.hpp/.cpp).

#include "situated/dds/config.hpp"
#include "situated/dds/qos.hpp"
#include "situated/dds/reader.hpp"
#include "situated/dds/topic.hpp"
#include "situated/dds/writer.hpp"
#include "situated/msgs/types.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace situated::msgs::topics {

// ROS topic names (relative to the robot's namespace; see dds::ros_topic_name).
inline constexpr std::string_view kScan = "/scan";
inline constexpr std::string_view kCmdVel = "/cmd_vel";
inline constexpr std::string_view kCmdMotion = "/cmd_motion";
inline constexpr std::string_view kOdom = "/odom";
inline constexpr std::string_view kGroundTruth = "/ground_truth";
inline constexpr std::string_view kRangeProfile = "/range_profile";
inline constexpr std::string_view kBranchEvent = "/branch_event";
inline constexpr std::string_view kCollision = "/collision";
inline constexpr std::string_view kObstacles = "/obstacles";
inline constexpr std::string_view kSensoryInput = "/sensory_input";
inline constexpr std::string_view kSituation = "/situation";
inline constexpr std::string_view kCodebook = "/codebook";
inline constexpr std::string_view kModel = "/model";
inline constexpr std::string_view kTrainRequest = "/train_request";
inline constexpr std::string_view kSituatorCommand = "/situator_command";
inline constexpr std::string_view kDetectorGate = "/detector_gate";
inline constexpr std::string_view kLookaheadRequest = "/lookahead_request";
inline constexpr std::string_view kLookaheadReply = "/lookahead_reply";
inline constexpr std::string_view kPlan = "/plan";
inline constexpr std::string_view kHealth = "/health";
inline constexpr std::string_view kGoal = "/goal";

// How a topic's writers are configured.
enum class QosClass {
  Sensor,   // dds::QosProfile::sensor(lockstep)
  Event,    // dds::QosProfile::event()
  Latched,  // dds::QosProfile::latched(depth)
};

// The writer-side QoS of a topic of that class.
dds::QosProfile profile(QosClass qos_class, int32_t depth, bool lockstep);

// One registry entry.
template <class T>
struct Spec {
  using type = T;
  std::string_view name;
  QosClass qos_class;
  int32_t depth = 1;  // Latched only: how many samples late joiners get

  dds::QosProfile qos(bool lockstep) const { return profile(qos_class, depth, lockstep); }
};

// The registry: one line per topic.
inline constexpr std::tuple kRegistry{
    Spec<LaserScan>{kScan, QosClass::Sensor},
    Spec<Twist>{kCmdVel, QosClass::Sensor},
    Spec<MotionCommand>{kCmdMotion, QosClass::Sensor},
    Spec<Odometry>{kOdom, QosClass::Sensor},
    Spec<Odometry>{kGroundTruth, QosClass::Sensor},
    Spec<RangeProfile>{kRangeProfile, QosClass::Sensor},
    Spec<BranchEvent>{kBranchEvent, QosClass::Event},
    Spec<Collision>{kCollision, QosClass::Event},
    Spec<Obstacle>{kObstacles, QosClass::Event},
    Spec<SensoryInput>{kSensoryInput, QosClass::Event},
    Spec<Situation>{kSituation, QosClass::Event},
    Spec<Codebook>{kCodebook, QosClass::Latched, 1},
    Spec<Model>{kModel, QosClass::Latched, 1},
    Spec<TrainRequest>{kTrainRequest, QosClass::Latched, 1},
    Spec<SituatorCommand>{kSituatorCommand, QosClass::Event},
    Spec<DetectorGate>{kDetectorGate, QosClass::Latched, 1},
    Spec<LookaheadRequest>{kLookaheadRequest, QosClass::Event},
    Spec<LookaheadReply>{kLookaheadReply, QosClass::Event},
    Spec<Plan>{kPlan, QosClass::Latched, 1},
    Spec<Health>{kHealth, QosClass::Latched, 1},
    Spec<Goal>{kGoal, QosClass::Latched, 1},
};

// Calls f(spec) for every registry entry, in registry order (spec is a Spec<T>).
template <class F>
void for_each(F&& f) {
  std::apply([&f](const auto&... spec) { (f(spec), ...); }, kRegistry);
}

// The type-independent view of a registry entry.
struct Info {
  std::string_view name;       // "/scan"
  std::string_view type_name;  // DDS type name, "sensor_msgs::msg::dds_::LaserScan_"
  const dds_topic_descriptor_t* descriptor;
  QosClass qos_class;
  int32_t depth;
  dds::QosProfile qos(bool lockstep) const { return profile(qos_class, depth, lockstep); }
};

// A ROS topic name that is not in the registry; what() lists the known ones.
class UnknownTopic : public std::invalid_argument {
 public:
  explicit UnknownTopic(std::string_view ros_name);
};

// "/scan" and "scan" (and "scan/") name the same topic.
std::string canonical_name(std::string_view ros_name);

const std::vector<Info>& all();                          // registry order
std::optional<Info> find(std::string_view ros_name);     // nullopt if unknown
const Info& get(std::string_view ros_name);              // throws UnknownTopic
std::string known_names();                               // "/scan, /cmd_vel, ..."
dds::QosProfile qos(std::string_view ros_name, bool lockstep);  // writer side; throws UnknownTopic

// Typed endpoints for a registered topic: DDS name dds::ros_topic_name(ns, ros_name), the
// registry's writer-side QoS (readers use it too: services match their peers exactly).
// Throws UnknownTopic, or std::invalid_argument if ros_name is registered with another type.
void check_type(const Info& info, const dds_topic_descriptor_t* descriptor);

template <class T>
dds::Writer<T> make_writer(const dds::Participant& participant, std::string_view ros_name,
                           bool lockstep, std::string_view ns = "") {
  const Info& info = get(ros_name);
  check_type(info, dds::TopicType<T>::descriptor());
  return dds::Writer<T>(participant, dds::ros_topic_name(ns, info.name), info.qos(lockstep));
}

template <class T>
dds::Reader<T> make_reader(const dds::Participant& participant, std::string_view ros_name,
                           bool lockstep, std::string_view ns = "") {
  const Info& info = get(ros_name);
  check_type(info, dds::TopicType<T>::descriptor());
  return dds::Reader<T>(participant, dds::ros_topic_name(ns, info.name), info.qos(lockstep));
}

}  // namespace situated::msgs::topics
