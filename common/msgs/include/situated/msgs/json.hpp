#pragma once
// JSON of every message type of idl/, and reading any registered topic as JSON.
//
// Field names are the ROS ones (header.stamp.sec, header.frame_id, ranges, ...); sequences and
// arrays are JSON arrays; uint8 fields are numbers; floats are written with the shortest
// decimal form that reads back as the same float (0.1f -> 0.1); NaN and +-inf become null.
//
//   nlohmann::json j = scan;            // any generated type
//   std::string line = j.dump();

#include "situated/dds/participant.hpp"
#include "situated/dds/qos.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/msgs/types.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

// nlohmann::json finds these by argument-dependent lookup: the generated types live in the
// global namespace, so do their to_json overloads.
void to_json(nlohmann::json& j, const dds_sequence_float& s);
void to_json(nlohmann::json& j, const dds_sequence_int32& s);
void to_json(nlohmann::json& j, const dds_sequence_double& s);
void to_json(nlohmann::json& j, const dds_sequence_uint8& s);
void to_json(nlohmann::json& j, const dds_sequence_uint32& s);
void to_json(nlohmann::json& j, const builtin_interfaces_msg_dds__Time_& m);
void to_json(nlohmann::json& j, const std_msgs_msg_dds__Header_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__Vector3_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__Point_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__Quaternion_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__Pose_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__Twist_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__PoseWithCovariance_& m);
void to_json(nlohmann::json& j, const geometry_msgs_msg_dds__TwistWithCovariance_& m);
void to_json(nlohmann::json& j, const sensor_msgs_msg_dds__LaserScan_& m);
void to_json(nlohmann::json& j, const nav_msgs_msg_dds__Odometry_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__RangeProfile_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__BranchEvent_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Collision_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__MotionCommand_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Obstacle_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__SensoryInput_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Situation_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Codebook_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Model_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__TrainRequest_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__SituatorCommand_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__DetectorGate_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__LookaheadRequest_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__LookaheadReply_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Plan_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Health_& m);
void to_json(nlohmann::json& j, const situated_msgs_msg_dds__Goal_& m);

namespace situated::msgs {

// A number as JSON: null if not finite; floats in their shortest round-trip decimal form.
nlohmann::json json_number(float v);
nlohmann::json json_number(double v);

// A reader of any registered topic (see topics.hpp) that hands out each sample as JSON.
// Move-only.
class AnyTopicReader {
 public:
  using Callback = std::function<void(const nlohmann::json& message, const dds_sample_info_t& info)>;

  // Reads ros_name (e.g. "/scan") in namespace ns with dds::QosProfile::reader_for() of the
  // topic's writer-side QoS, so it matches every writer of the topic. Throws
  // topics::UnknownTopic (what() lists the known topics) if ros_name is not registered.
  AnyTopicReader(const dds::Participant& participant, std::string_view ros_name,
                 std::string_view ns = "", bool lockstep = false);
  // The same with an explicit reader QoS.
  AnyTopicReader(const dds::Participant& participant, std::string_view ros_name,
                 std::string_view ns, const dds::QosProfile& reader_qos);
  ~AnyTopicReader();
  AnyTopicReader(AnyTopicReader&&) noexcept;
  AnyTopicReader& operator=(AnyTopicReader&&) noexcept;

  // Takes every available sample and calls f with the JSON of each valid one; returns their
  // number.
  size_t take_each(const Callback& f, size_t max_per_call = 64);

  uint32_t matched() const;
  bool wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const;
  void attach_to(dds::WaitSet& waitset) const;
  dds_entity_t handle() const;

  const std::string& ros_name() const;   // canonical: "/scan"
  const std::string& dds_name() const;   // "rt/<ns>/scan"
  std::string_view type_name() const;    // "sensor_msgs::msg::dds_::LaserScan_"
  const dds::QosProfile& qos() const;    // the reader's

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace situated::msgs
