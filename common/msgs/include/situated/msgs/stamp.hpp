#pragma once
// builtin_interfaces/Time <-> seconds, and the yaw of a geometry_msgs orientation.
#include <cmath>
#include <cstdint>

#include "situated/msgs/types.hpp"

namespace situated::msgs {

inline Time to_stamp(double seconds) {
  Time t{};
  double whole = std::floor(seconds);
  int64_t ns = std::llround((seconds - whole) * 1e9);
  if (ns >= 1000000000) {
    whole += 1.0;
    ns -= 1000000000;
  }
  t.sec = static_cast<int32_t>(whole);
  t.nanosec = static_cast<uint32_t>(ns);
  return t;
}

inline double from_stamp(const Time& t) { return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec); }

// rad, rotation about z of a unit quaternion.
inline double yaw_of(const Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace situated::msgs
