#include "situated/msgs/schema.hpp"

#include <map>
#include <string>
#include <vector>

#include "situated/msgs/idl.hpp"

namespace situated::msgs {

namespace {

// The ROS 2 (Humble) definitions, comments left out, names fully qualified.
const std::map<std::string, std::string>& definitions() {
  static const std::map<std::string, std::string> d{
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
      {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
      {"geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
      {"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/Transform", "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"},
      {"sensor_msgs/LaserScan",
       "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
       "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\n"
       "float32[] intensities\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"nav_msgs/MapMetaData",
       "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
       "geometry_msgs/Pose origin\n"},
      {"nav_msgs/OccupancyGrid", "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
  };
  return d;
}

// The message types a definition refers to ("pkg/Name" fields), depth first, each once.
void dependencies(const std::string& type, std::vector<std::string>& out) {
  const std::string& text = definitions().at(type);
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    std::string field_type = line.substr(0, line.find(' '));
    field_type = field_type.substr(0, field_type.find('['));
    if (field_type.find('/') == std::string::npos || definitions().count(field_type) == 0) continue;
    bool seen = false;
    for (const std::string& s : out) seen = seen || s == field_type;
    if (seen) continue;
    out.push_back(field_type);
    dependencies(field_type, out);
  }
}

// "pkg/Name" -> the ros2msg schema "pkg/msg/Name" with the definitions it uses.
Schema ros2msg(const std::string& type) {
  std::string text = definitions().at(type);
  std::vector<std::string> deps;
  dependencies(type, deps);
  for (const std::string& d : deps)
    text += std::string(80, '=') + "\nMSG: " + d + "\n" + definitions().at(d);
  const size_t slash = type.find('/');
  return {type.substr(0, slash) + "/msg" + type.substr(slash), "ros2msg", text};
}

}  // namespace

Schema schema_of(std::string_view dds_type_name) {
  // "sensor_msgs::msg::dds_::LaserScan_" -> "sensor_msgs/LaserScan", if it is a ROS type here.
  const std::string n(dds_type_name);
  const size_t dds = n.find("::msg::dds_::");
  if (dds != std::string::npos && n.size() > dds + 13 && n.back() == '_') {
    const std::string type = n.substr(0, dds) + "/" + n.substr(dds + 13, n.size() - dds - 14);
    if (n.rfind("situated_msgs::", 0) != 0 && definitions().count(type)) return ros2msg(type);
  }
  return {n, "omgidl", std::string(idl_text())};
}

Schema occupancy_grid_schema() { return ros2msg("nav_msgs/OccupancyGrid"); }
Schema tf_message_schema() { return ros2msg("tf2_msgs/TFMessage"); }

}  // namespace situated::msgs
