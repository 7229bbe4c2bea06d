#pragma once
// A motion set-point as a /cmd_motion message and back, at the service edge (the kernels know no
// DDS): one field list for the branch detector that writes it and the simulator that reads it.
#include <cmath>

#include "situated/core/motion.hpp"
#include "situated/msgs/types.hpp"

namespace situated::msgs {

// The set-point's fields into m (header left to the caller).
inline void fill(MotionCommand& m, const MotionSetpoint& sp) {
  m.linear = sp.linear;
  m.angular = sp.angular;
  m.heading = sp.heading;
  m.yaw_gain = sp.yaw_gain;
  m.max_yaw_rate = sp.max_yaw_rate;
  m.stop_after = sp.stop_after;
  m.yaw_limit = sp.yaw_limit;
}

// Why m is not a usable set-point, or nullptr.
inline const char* check_motion(const MotionCommand& m) {
  if (!std::isfinite(m.linear) || !std::isfinite(m.angular) || !std::isfinite(m.heading) || !std::isfinite(m.yaw_gain))
    return "non-finite speed, heading or gain";
  if (std::isnan(m.max_yaw_rate) || std::isnan(m.stop_after) || std::isnan(m.yaw_limit) || m.max_yaw_rate < 0.0 ||
      m.stop_after < 0.0 || m.yaw_limit < 0.0)
    return "limits must be >= 0 (+inf: none)";
  return nullptr;
}

inline MotionSetpoint setpoint_of(const MotionCommand& m) {
  return MotionSetpoint{m.linear, m.angular, m.heading, m.yaw_gain, m.max_yaw_rate, m.stop_after, m.yaw_limit};
}

}  // namespace situated::msgs
