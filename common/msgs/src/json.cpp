#include "situated/msgs/json.hpp"

#include "situated/dds/config.hpp"
#include "situated/dds/reader.hpp"
#include "situated/msgs/topics.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <utility>

using nlohmann::json;
using situated::msgs::json_number;

namespace {

std::string str(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

template <class Seq>
json sequence_numbers(const Seq& s) {
  json out = json::array();
  if (s._buffer == nullptr) return out;
  out.get_ref<json::array_t&>().reserve(s._length);
  for (uint32_t i = 0; i < s._length; ++i) out.push_back(json_number(s._buffer[i]));
  return out;
}

template <size_t N>
json array_numbers(const double (&a)[N]) {
  json out = json::array();
  out.get_ref<json::array_t&>().reserve(N);
  for (const double v : a) out.push_back(json_number(v));
  return out;
}

}  // namespace

namespace situated::msgs {

json json_number(float v) {
  if (!std::isfinite(v)) return nullptr;
  // The shortest decimal that reads back as v, as a double: 0.1f -> 0.1, not 0.100000001490116.
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, v);
  double d = static_cast<double>(v);
  if (written.ec == std::errc()) std::from_chars(buffer, written.ptr, d);
  return d;
}

json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace situated::msgs

void to_json(json& j, const dds_sequence_float& s) { j = sequence_numbers(s); }
void to_json(json& j, const dds_sequence_double& s) { j = sequence_numbers(s); }

void to_json(json& j, const dds_sequence_uint8& s) {
  j = json::array();
  if (s._buffer == nullptr) return;
  for (uint32_t i = 0; i < s._length; ++i) j.push_back(s._buffer[i]);
}

void to_json(json& j, const dds_sequence_uint32& s) {
  j = json::array();
  if (s._buffer == nullptr) return;
  for (uint32_t i = 0; i < s._length; ++i) j.push_back(s._buffer[i]);
}

void to_json(json& j, const dds_sequence_int32& s) {
  j = json::array();
  if (s._buffer == nullptr) return;
  for (uint32_t i = 0; i < s._length; ++i) j.push_back(s._buffer[i]);
}

void to_json(json& j, const builtin_interfaces_msg_dds__Time_& m) {
  j = json{{"sec", m.sec}, {"nanosec", m.nanosec}};
}

void to_json(json& j, const std_msgs_msg_dds__Header_& m) {
  j = json{{"stamp", m.stamp}, {"frame_id", str(m.frame_id)}};
}

void to_json(json& j, const geometry_msgs_msg_dds__Vector3_& m) {
  j = json{{"x", json_number(m.x)}, {"y", json_number(m.y)}, {"z", json_number(m.z)}};
}

void to_json(json& j, const geometry_msgs_msg_dds__Point_& m) {
  j = json{{"x", json_number(m.x)}, {"y", json_number(m.y)}, {"z", json_number(m.z)}};
}

void to_json(json& j, const geometry_msgs_msg_dds__Quaternion_& m) {
  j = json{{"x", json_number(m.x)},
           {"y", json_number(m.y)},
           {"z", json_number(m.z)},
           {"w", json_number(m.w)}};
}

void to_json(json& j, const geometry_msgs_msg_dds__Pose_& m) {
  j = json{{"position", m.position}, {"orientation", m.orientation}};
}

void to_json(json& j, const geometry_msgs_msg_dds__Twist_& m) {
  j = json{{"linear", m.linear}, {"angular", m.angular}};
}

void to_json(json& j, const geometry_msgs_msg_dds__PoseWithCovariance_& m) {
  j = json{{"pose", m.pose}, {"covariance", array_numbers(m.covariance)}};
}

void to_json(json& j, const geometry_msgs_msg_dds__TwistWithCovariance_& m) {
  j = json{{"twist", m.twist}, {"covariance", array_numbers(m.covariance)}};
}

void to_json(json& j, const sensor_msgs_msg_dds__LaserScan_& m) {
  j = json{{"header", m.header},
           {"angle_min", json_number(m.angle_min)},
           {"angle_max", json_number(m.angle_max)},
           {"angle_increment", json_number(m.angle_increment)},
           {"time_increment", json_number(m.time_increment)},
           {"scan_time", json_number(m.scan_time)},
           {"range_min", json_number(m.range_min)},
           {"range_max", json_number(m.range_max)},
           {"ranges", m.ranges},
           {"intensities", m.intensities}};
}

void to_json(json& j, const nav_msgs_msg_dds__Odometry_& m) {
  j = json{{"header", m.header},
           {"child_frame_id", str(m.child_frame_id)},
           {"pose", m.pose},
           {"twist", m.twist}};
}

void to_json(json& j, const situated_msgs_msg_dds__RangeProfile_& m) {
  j = json{{"header", m.header},
           {"angle_min", json_number(m.angle_min)},
           {"angle_increment", json_number(m.angle_increment)},
           {"range_min", json_number(m.range_min)},
           {"range_max", json_number(m.range_max)},
           {"ranges", m.ranges},
           {"profile", m.profile},
           {"maxima", m.maxima}};
}

void to_json(json& j, const situated_msgs_msg_dds__BranchEvent_& m) {
  j = json{{"header", m.header},
           {"seq", m.seq},
           {"kind", m.kind},
           {"kind_name", situated::msgs::branch_event::kind_name(m.kind)},
           {"decision", m.decision},
           {"decision_source", m.decision_source},
           {"decision_source_name", situated::msgs::branch_event::source_name(m.decision_source)},
           {"travel_distance", json_number(m.travel_distance)},
           {"profile", m.profile},
           {"awaiting_plan", m.awaiting_plan}};
}

void to_json(json& j, const situated_msgs_msg_dds__Collision_& m) {
  j = json{{"header", m.header},
           {"count", m.count},
           {"x", json_number(m.x)},
           {"y", json_number(m.y)}};
}

void to_json(json& j, const situated_msgs_msg_dds__MotionCommand_& m) {
  j = json{{"header", m.header},
           {"linear", json_number(m.linear)},
           {"angular", json_number(m.angular)},
           {"heading", json_number(m.heading)},
           {"yaw_gain", json_number(m.yaw_gain)},
           {"max_yaw_rate", json_number(m.max_yaw_rate)},
           {"stop_after", json_number(m.stop_after)},
           {"yaw_limit", json_number(m.yaw_limit)}};
}

void to_json(json& j, const situated_msgs_msg_dds__Obstacle_& m) {
  j = json{{"header", m.header},
           {"id", m.id},
           {"action", m.action},
           {"action_name", situated::msgs::obstacle::action_name(m.action)},
           {"shape", m.shape},
           {"shape_name", situated::msgs::obstacle::shape_name(m.shape)},
           {"x", json_number(m.x)},
           {"y", json_number(m.y)},
           {"radius", json_number(m.radius)},
           {"size_x", json_number(m.size_x)},
           {"size_y", json_number(m.size_y)},
           {"yaw", json_number(m.yaw)}};
}

void to_json(json& j, const situated_msgs_msg_dds__SensoryInput_& m) {
  j = json{{"header", m.header},   {"seq", m.seq},       {"kind", m.kind},
           {"decision", m.decision}, {"winner", m.winner}, {"codebook_version", m.codebook_version},
           {"p", m.p}, {"awaiting_plan", m.awaiting_plan}};
}

void to_json(json& j, const situated_msgs_msg_dds__Situation_& m) {
  j = json{{"header", m.header},         {"seq", m.seq},         {"situated", m.situated},
           {"steps", m.steps},           {"model_version", m.model_version},
           {"context", m.context},       {"p", m.p},             {"predicted", m.predicted},
           {"error", m.error},           {"episode", m.episode},
           {"decision", m.decision}, {"awaiting_plan", m.awaiting_plan}, {"replayed", m.replayed}};
}

void to_json(json& j, const situated_msgs_msg_dds__Codebook_& m) {
  j = json{{"header", m.header},       {"version", m.version},   {"dims", m.dims},
           {"side", m.side},           {"input_dim", m.input_dim},
           {"address_lo", json_number(m.address_lo)}, {"address_hi", json_number(m.address_hi)},
           {"weights", m.weights}, {"manhattan", m.manhattan}};
}

void to_json(json& j, const situated_msgs_msg_dds__Model_& m) {
  j = json{{"header", m.header},   {"version", m.version}, {"codebook_version", m.codebook_version},
           {"p_dim", m.p_dim},     {"c_dim", m.c_dim},     {"hidden", m.hidden},
           {"mse_per_output_unit", json_number(m.mse_per_output_unit)}, {"params", m.params},
           {"samples", m.samples}, {"iterations", m.iterations}, {"runs", m.runs},
           {"train_seconds", json_number(m.train_seconds)}, {"request_id", m.request_id},
           {"train_mode", str(m.train_mode)}};
}

void to_json(json& j, const situated_msgs_msg_dds__TrainRequest_& m) {
  j = json{{"header", m.header}, {"id", m.id}, {"samples", m.samples}};
}

void to_json(json& j, const situated_msgs_msg_dds__SituatorCommand_& m) {
  j = json{{"header", m.header},
           {"id", m.id},
           {"action", m.action},
           {"action_name", situated::msgs::situator_command::action_name(m.action)},
           {"from_seq", m.from_seq}};
}

void to_json(json& j, const situated_msgs_msg_dds__DetectorGate_& m) {
  j = json{{"header", m.header}, {"enabled", m.enabled}, {"through_seq", m.through_seq}, {"goal_id", m.goal_id}};
}

void to_json(json& j, const situated_msgs_msg_dds__LookaheadRequest_& m) {
  j = json{{"header", m.header}, {"id", m.id}, {"context", m.context}, {"p0", m.p0}, {"program", m.program}};
}

void to_json(json& j, const situated_msgs_msg_dds__LookaheadReply_& m) {
  j = json{{"header", m.header},       {"id", m.id},          {"model_version", m.model_version},
           {"p_dim", m.p_dim},         {"steps", m.steps},    {"predicted", m.predicted},
           {"contexts", m.contexts},   {"error", str(m.error)}};
}

void to_json(json& j, const situated_msgs_msg_dds__Plan_& m) {
  j = json{{"header", m.header},
           {"id", m.id},
           {"status", m.status},
           {"status_name", situated::msgs::plan_status::name(m.status)},
           {"goal_id", m.goal_id},
           {"model_version", m.model_version},
           {"situation_seq", m.situation_seq},
           {"planner", str(m.planner)},
           {"program", m.program},
           {"predicted", m.predicted},
           {"goal", m.goal},
           {"cost", json_number(m.cost)},
           {"cost_goal", json_number(m.cost_goal)},
           {"cost_distance", json_number(m.cost_distance)},
           {"cost_binary", json_number(m.cost_binary)},
           {"iterations", m.iterations},
           {"plan_ms", json_number(m.plan_ms)},
           {"alternatives", m.alternatives},
           {"alternative_lengths", m.alternative_lengths},
           {"alternative_costs", m.alternative_costs}};
}

void to_json(json& j, const situated_msgs_msg_dds__Health_& m) {
  j = json{{"header", m.header},         {"service", str(m.service)}, {"ns", str(m.ns)},
           {"host", str(m.host)},        {"pid", m.pid},              {"instance", str(m.instance)},
           {"state", m.state},
           {"state_name", situated::msgs::health::state_name(m.state)},
           {"detail", str(m.detail)},    {"uptime", json_number(m.uptime)},
           {"heartbeat_period_ms", m.heartbeat_period_ms}};
}

void to_json(json& j, const situated_msgs_msg_dds__Goal_& m) {
  j = json{{"header", m.header}, {"id", m.id},         {"active", m.active},
           {"p", m.p},           {"source", str(m.source)}, {"context", m.context}};
}

// The IDL constants' names, for people reading `situated echo` (the numbers stay beside them).
namespace situated::msgs {
namespace branch_event {
const char* kind_name(uint8_t kind) {
  switch (kind) {
    case kBranch: return "branch";
    case kTerminal: return "terminal";
    default: return "unknown";
  }
}
const char* source_name(uint8_t source) {
  switch (source) {
    case kSourceRandom: return "random";
    case kSourcePlan: return "plan";
    case kSourceNone: return "none";
    default: return "unknown";
  }
}
}  // namespace branch_event
namespace situator_command {
const char* action_name(uint8_t action) { return action == kReset ? "reset" : "unknown"; }
}  // namespace situator_command
namespace plan_status {
const char* name(uint8_t status) {
  switch (status) {
    case kNew: return "new";
    case kContinue: return "continue";
    case kNone: return "none";
    case kDone: return "done";
    default: return "unknown";
  }
}
}  // namespace plan_status
namespace obstacle {
const char* action_name(uint8_t action) {
  switch (action) {
    case kAdd: return "add";
    case kRemove: return "remove";
    case kClear: return "clear";
    default: return "unknown";
  }
}
const char* shape_name(uint8_t shape) {
  switch (shape) {
    case kCircle: return "circle";
    case kBox: return "box";
    default: return "unknown";
  }
}
}  // namespace obstacle
}  // namespace situated::msgs

namespace situated::msgs::health {
const char* state_name(uint8_t state) {
  switch (state) {
    case kStarting: return "starting";
    case kReady: return "ready";
    case kDegraded: return "degraded";
    case kStopped: return "stopped";
    default: return "unknown";
  }
}
}  // namespace situated::msgs::health

// ---- AnyTopicReader

namespace situated::msgs {

struct AnyTopicReader::Impl {
  std::string ros_name;
  std::string dds_name;
  std::string_view type_name;
  dds::QosProfile qos;

  Impl(std::string ros, std::string dds_topic, std::string_view type, const dds::QosProfile& q)
      : ros_name(std::move(ros)), dds_name(std::move(dds_topic)), type_name(type), qos(q) {}
  virtual ~Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  virtual size_t take_each(const Callback& f, size_t max_per_call) = 0;
  virtual const dds::detail::ReaderBase& reader() const = 0;
};

namespace {

template <class T>
struct TypedImpl final : AnyTopicReader::Impl {
  dds::Reader<T> typed;

  TypedImpl(const dds::Participant& participant, std::string ros, std::string dds_topic,
            std::string_view type, const dds::QosProfile& q)
      : Impl(std::move(ros), std::move(dds_topic), type, q), typed(participant, dds_name, q) {}

  size_t take_each(const AnyTopicReader::Callback& f, size_t max_per_call) override {
    return typed.take_each(
        [&f](const T& sample, const dds_sample_info_t& info) {
          const json j = sample;
          f(j, info);
        },
        max_per_call);
  }
  const dds::detail::ReaderBase& reader() const override { return typed; }
};

}  // namespace

AnyTopicReader::AnyTopicReader(const dds::Participant& participant, std::string_view ros_name,
                               std::string_view ns, bool lockstep)
    : AnyTopicReader(participant, ros_name, ns,
                     dds::QosProfile::reader_for(topics::qos(ros_name, lockstep))) {}

AnyTopicReader::AnyTopicReader(const dds::Participant& participant, std::string_view ros_name,
                               std::string_view ns, const dds::QosProfile& reader_qos) {
  const topics::Info& info = topics::get(ros_name);  // throws UnknownTopic
  topics::for_each([&](const auto& spec) {
    using T = typename std::remove_cvref_t<decltype(spec)>::type;
    if (impl_ != nullptr || spec.name != info.name) return;
    impl_ = std::make_unique<TypedImpl<T>>(participant, std::string(info.name),
                                           dds::ros_topic_name(ns, info.name), info.type_name,
                                           reader_qos);
  });
}

AnyTopicReader::~AnyTopicReader() = default;
AnyTopicReader::AnyTopicReader(AnyTopicReader&&) noexcept = default;
AnyTopicReader& AnyTopicReader::operator=(AnyTopicReader&&) noexcept = default;

size_t AnyTopicReader::take_each(const Callback& f, size_t max_per_call) {
  return impl_->take_each(f, max_per_call);
}

uint32_t AnyTopicReader::matched() const { return impl_->reader().matched(); }

bool AnyTopicReader::wait_for_matched(uint32_t n, std::chrono::milliseconds timeout) const {
  return impl_->reader().wait_for_matched(n, timeout);
}

void AnyTopicReader::attach_to(dds::WaitSet& waitset) const { waitset.attach_reader(handle()); }

dds_entity_t AnyTopicReader::handle() const { return impl_->reader().handle(); }
const std::string& AnyTopicReader::ros_name() const { return impl_->ros_name; }
const std::string& AnyTopicReader::dds_name() const { return impl_->dds_name; }
std::string_view AnyTopicReader::type_name() const { return impl_->type_name; }
const dds::QosProfile& AnyTopicReader::qos() const { return impl_->qos; }

}  // namespace situated::msgs
