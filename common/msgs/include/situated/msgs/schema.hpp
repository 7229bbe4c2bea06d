#pragma once
// The schema of a message type as Foxglove, Lichtblick and ROS 2 tools read it (MCAP channels of
// `situated record`, channels of `situated view`): the standard ROS 2 types as ros2msg under
// their ROS names ("sensor_msgs/msg/LaserScan", the .msg text followed by every definition it
// uses, as rosbag2 writes them), so those tools recognise them; the project's own types as
// omgidl (the project's IDL, named by the DDS type). Both describe the same CDR bytes.
#include <string>
#include <string_view>

namespace situated::msgs {

struct Schema {
  std::string name;      // "sensor_msgs/msg/LaserScan" or "situated_msgs::msg::dds_::BranchEvent_"
  std::string encoding;  // "ros2msg" or "omgidl"
  std::string text;
};

// For a DDS type name of the registry ("sensor_msgs::msg::dds_::LaserScan_", ...).
Schema schema_of(std::string_view dds_type_name);

// Two ROS types no service publishes, which `situated view` makes: the workspace as a map, and
// the robot's true pose as a transform (ros2msg).
Schema occupancy_grid_schema();  // nav_msgs/msg/OccupancyGrid
Schema tf_message_schema();      // tf2_msgs/msg/TFMessage

}  // namespace situated::msgs
