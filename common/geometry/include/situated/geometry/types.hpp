// Basic planar types shared by the geometry kernel. Units: metres, radians.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <numbers>

namespace situated::geometry {

// A point or direction in the world frame, m.
using Vec2 = Eigen::Vector2d;

// A planar pose: position in m, heading in rad (0 = +x, counter-clockwise positive).
struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad

  Vec2 position() const { return Vec2(x, y); }
};

// An axis-aligned box in the world frame.
struct Bounds {
  Vec2 min = Vec2::Zero();  // m, lower-left corner
  Vec2 max = Vec2::Zero();  // m, upper-right corner

  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
  bool contains(const Eigen::Ref<const Vec2>& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

// The angle wrapped into [-pi, pi).
inline double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Shift to [0, 2pi), then back by pi.
  double a = std::fmod(angle + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

// The 2-D cross product (z component of a x b).
inline double cross2(const Eigen::Ref<const Vec2>& a, const Eigen::Ref<const Vec2>& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Result of casting one ray.
struct RayHit {
  double distance = 0.0;  // m, to the first solid surface, or the max range when !hit
  bool hit = false;       // false: nothing solid within the max range
};

}  // namespace situated::geometry
