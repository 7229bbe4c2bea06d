#include "situated/geometry/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace situated::geometry {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void validate_obstacle(const TemporaryObstacle& o) {
  const std::string what = "obstacle " + std::to_string(o.id);
  if (!o.centre.allFinite()) throw std::invalid_argument(what + ": centre is not finite");
  switch (o.shape) {
    case ObstacleShape::kCircle:
      if (!(o.radius > 0.0) || !std::isfinite(o.radius)) {
        throw std::invalid_argument(what + ": circle radius must be positive and finite");
      }
      return;
    case ObstacleShape::kBox:
      if (!(o.size_x > 0.0) || !(o.size_y > 0.0) || !std::isfinite(o.size_x) ||
          !std::isfinite(o.size_y)) {
        throw std::invalid_argument(what + ": box size_x and size_y must be positive and finite");
      }
      if (!std::isfinite(o.yaw)) throw std::invalid_argument(what + ": box yaw is not finite");
      return;
  }
  throw std::invalid_argument(what + ": unknown shape " +
                              std::to_string(static_cast<int>(o.shape)));
}

CompiledObstacle compile_obstacle(const TemporaryObstacle& o) {
  CompiledObstacle c;
  c.shape = o.shape;
  c.cx = o.centre.x();
  c.cy = o.centre.y();
  c.radius = o.radius;
  c.half_x = 0.5 * o.size_x;
  c.half_y = 0.5 * o.size_y;
  c.cos_yaw = std::cos(o.yaw);
  c.sin_yaw = std::sin(o.yaw);
  return c;
}

double obstacle_ray_entry(const CompiledObstacle& o, double ox, double oy, double dx, double dy) {
  const double wx = ox - o.cx;
  const double wy = oy - o.cy;
  if (o.shape == ObstacleShape::kCircle) {
    // |w + t d|^2 = r^2 with |d| = 1: t^2 + 2 b t + c = 0.
    const double b = wx * dx + wy * dy;
    const double c = wx * wx + wy * wy - o.radius * o.radius;
    if (c <= 0.0) return 0.0;
    const double disc = b * b - c;
    if (disc < 0.0 || b > 0.0) return kInf;
    return -b - std::sqrt(disc);
  }
  // Box: origin and direction in the box frame, then the slab method.
  const double lx = o.cos_yaw * wx + o.sin_yaw * wy;
  const double ly = -o.sin_yaw * wx + o.cos_yaw * wy;
  const double ldx = o.cos_yaw * dx + o.sin_yaw * dy;
  const double ldy = -o.sin_yaw * dx + o.cos_yaw * dy;
  if (std::abs(lx) <= o.half_x && std::abs(ly) <= o.half_y) return 0.0;
  double t_in = 0.0;
  double t_out = kInf;
  auto slab = [&](double l, double d, double half) {
    if (d == 0.0) return std::abs(l) <= half;
    double ta = (-half - l) / d;
    double tb = (half - l) / d;
    if (ta > tb) std::swap(ta, tb);
    t_in = std::max(t_in, ta);
    t_out = std::min(t_out, tb);
    return t_in <= t_out;
  };
  if (!slab(lx, ldx, o.half_x) || !slab(ly, ldy, o.half_y)) return kInf;
  return t_in;
}

double obstacle_distance(const CompiledObstacle& o, double px, double py) {
  const double wx = px - o.cx;
  const double wy = py - o.cy;
  if (o.shape == ObstacleShape::kCircle) {
    return std::max(0.0, std::sqrt(wx * wx + wy * wy) - o.radius);
  }
  // Box: distance from the point in the box frame to the rectangle [-h, h].
  const double qx = std::max(0.0, std::abs(o.cos_yaw * wx + o.sin_yaw * wy) - o.half_x);
  const double qy = std::max(0.0, std::abs(-o.sin_yaw * wx + o.cos_yaw * wy) - o.half_y);
  return std::sqrt(qx * qx + qy * qy);
}

}  // namespace situated::geometry
