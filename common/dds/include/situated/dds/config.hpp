#pragma once
// situated's DDS configuration and ROS 2 topic naming.

#include <string>
#include <string_view>

namespace situated::dds {

// The text of deploy/cyclonedds-loopback.xml, embedded at build time. Participant uses it
// whenever the environment variable CYCLONEDDS_URI is unset or empty.
std::string loopback_config_xml();

// The highest DDS domain whose ports fit the loopback config: the RTPS default mapping with its
// MaxAutoParticipantIndex 100 gives 7400 + 250 d + 10 + 2 * 100 + 1 <= 65535.
inline constexpr unsigned kMaxLoopbackDomain = 231;

// The DDS topic name rmw_cyclonedds uses for a ROS 2 topic: "rt/" + namespace + "/" + name,
// with empty segments dropped, so leading, trailing and doubled slashes don't matter:
//   ("", "/scan") -> "rt/scan"   ("/robot1", "/scan") -> "rt/robot1/scan"
//   ("robot1", "scan") -> "rt/robot1/scan"   ("/robot1/", "scan/") -> "rt/robot1/scan"
// The namespace is always applied (also to names with a leading slash). Throws
// std::invalid_argument if ros_name has no non-empty segment.
std::string ros_topic_name(std::string_view ns, std::string_view ros_name);

}  // namespace situated::dds
