// Temporary obstacles: circles and oriented boxes added to and removed from a world at run time
// (the paper's "temporary geometrical changes in the workspace").
#pragma once

#include "situated/geometry/types.hpp"

#include <cstdint>

namespace situated::geometry {

// Values match situated_msgs::msg::SHAPE_* (idl/situated_msgs.idl).
enum class ObstacleShape : std::uint8_t { kCircle = 0, kBox = 1 };

struct TemporaryObstacle {
  std::uint32_t id = 0;
  ObstacleShape shape = ObstacleShape::kCircle;
  Vec2 centre = Vec2::Zero();  // m, world frame
  double radius = 0.0;         // m, kCircle
  double size_x = 0.0;         // m, kBox: full extent along the box's own x axis
  double size_y = 0.0;         // m, kBox: full extent along the box's own y axis
  double yaw = 0.0;            // rad, kBox orientation of its x axis
};

// Throws std::invalid_argument unless the obstacle's numbers are finite and its size positive.
void validate_obstacle(const TemporaryObstacle& obstacle);

// An obstacle reduced to what the hot path needs.
struct CompiledObstacle {
  ObstacleShape shape = ObstacleShape::kCircle;
  double cx = 0.0;  // m, centre
  double cy = 0.0;  // m
  double radius = 0.0;   // m, kCircle
  double half_x = 0.0;   // m, kBox
  double half_y = 0.0;   // m, kBox
  double cos_yaw = 1.0;  // kBox
  double sin_yaw = 0.0;  // kBox
};

CompiledObstacle compile_obstacle(const TemporaryObstacle& obstacle);

// Ray parameter, m, where the ray o + t d (d a unit vector) enters the obstacle; 0 when o is
// inside; +infinity when it misses.
double obstacle_ray_entry(const CompiledObstacle& obstacle, double ox, double oy, double dx,
                          double dy);

// Distance, m, from p to the obstacle; 0 inside.
double obstacle_distance(const CompiledObstacle& obstacle, double px, double py);

}  // namespace situated::geometry
