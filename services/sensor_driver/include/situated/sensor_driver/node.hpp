#pragma once
// The sensor_driver service: /scan (sensor_msgs/LaserScan, from our simulator or any ROS 2
// robot) -> /range_profile (situated_msgs/RangeProfile). Parameters: docs/services/sensor_driver.md.
#include "situated/sensor_driver/range_profile.hpp"
#include "situated/service/service.hpp"

namespace situated::sensor_driver {

struct NodeConfig {
  ProfileConfig profile;
};
NodeConfig default_node_config();
void declare(service::Params& p, NodeConfig& cfg);
int run(service::Context& ctx, const NodeConfig& cfg);

}  // namespace situated::sensor_driver
