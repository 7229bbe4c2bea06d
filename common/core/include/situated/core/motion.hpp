#pragma once
// The motion set-point the navigation level hands to the robot's base once per scan, and the
// law by which the base tracks it at its own control rate until the next one.
//
// YAMABICO measured ranges every 150 ms, drove its wheels on board and ran its navigation
// level on a host (paper, section 3): the wheels were not held at one command between scans.
// Here the base carries eq. (1) forward between scans: the focus direction theta_f of the last
// scan, less the yaw turned since, sets the yaw rate at every control tick. A plain twist
// (/cmd_vel) is the set-point with yaw_gain = 0. Pure math: no DDS, no logging.
#include <algorithm>
#include <cmath>
#include <limits>

namespace situated {

struct MotionSetpoint {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double linear = 0.0;          // m/s, forward speed (negative: backwards)
  double angular = 0.0;         // rad/s, yaw rate added to the heading term
  double heading = 0.0;         // rad, direction to steer to, relative to the heading when given
  double yaw_gain = 0.0;        // 1/s, yaw rate per rad of heading error (eq. (1): k_p / wheel_base)
  double max_yaw_rate = kNone;  // rad/s, limit of the commanded yaw rate
  double stop_after = kNone;    // m, path after which the base stops translating
  double yaw_limit = kNone;     // rad, |yaw turned| at which the base stops turning
};

// What the base has done since the set-point was given, from its own encoders.
struct MotionProgress {
  double turned = 0.0;     // rad, yaw turned (counter-clockwise positive)
  double travelled = 0.0;  // m, path length (always >= 0)
};

struct WheelTwist {
  double linear = 0.0;   // m/s
  double angular = 0.0;  // rad/s
};

// The command of the next control tick of dt seconds, chosen so that the tick ends exactly at
// stop_after and at yaw_limit rather than beyond them.
inline WheelTwist track(const MotionSetpoint& s, const MotionProgress& p, double dt) {
  WheelTwist out;
  // eq. (1) carried forward: V_dif / wheel_base = k_p / wheel_base * (theta_f - yaw turned).
  double w = s.angular + s.yaw_gain * (s.heading - p.turned);
  w = std::clamp(w, -s.max_yaw_rate, s.max_yaw_rate);
  const double yaw_left = s.yaw_limit - std::abs(p.turned);
  if (yaw_left <= 0.0) w = 0.0;
  else if (std::abs(w) * dt > yaw_left) w = std::copysign(yaw_left / dt, w);
  double v = s.linear;
  const double path_left = s.stop_after - p.travelled;
  if (path_left <= 0.0) v = 0.0;
  else if (std::abs(v) * dt > path_left) v = std::copysign(path_left / dt, v);
  out.linear = v;
  out.angular = w;
  return out;
}

// The command a base without a control level of its own holds until the next scan (the
// set-point at the moment it is given), e.g. as /cmd_vel for a ROS 2 robot.
inline WheelTwist initial_twist(const MotionSetpoint& s) {
  return track(s, MotionProgress{}, 0.0);
}

}  // namespace situated
