// The simulated world: a static map (occupancy grid or polygons) plus temporary obstacles.
#pragma once

#include "situated/geometry/grid_world.hpp"
#include "situated/geometry/obstacles.hpp"
#include "situated/geometry/polygon_world.hpp"
#include "situated/geometry/types.hpp"

#include <cstdint>
#include <variant>
#include <vector>

namespace situated::geometry {

// Queries combine the static map with the temporary obstacles; solid space is the union of both.
// Queries are const and safe to run concurrently; adding or removing obstacles is not safe
// concurrently with queries.
class World {
 public:
  explicit World(GridWorld grid);
  explicit World(PolygonWorld polygons);
  // Shorthand for World(GridWorld(grid, config)).
  static World from_grid(OccupancyGrid grid,
                         const GridWorldConfig& config = grid_world_config_defaults());

  bool is_grid() const { return std::holds_alternative<GridWorld>(static_); }
  bool is_polygons() const { return std::holds_alternative<PolygonWorld>(static_); }
  // The static map; nullptr when the world is of the other kind.
  const GridWorld* grid() const { return std::get_if<GridWorld>(&static_); }
  const PolygonWorld* polygons() const { return std::get_if<PolygonWorld>(&static_); }
  // Box around the static map's free space (grid extent or polygon bounds).
  Bounds bounds() const;

  // Distance, m, from origin along the world-frame angle (rad) to the first solid surface, or
  // max_range when nothing solid lies within it.
  double raycast(const Eigen::Ref<const Vec2>& origin, double angle, double max_range) const {
    return raycast_hit(origin, angle, max_range).distance;
  }
  // The same with a flag telling a hit from "nothing within max_range".
  RayHit raycast_hit(const Eigen::Ref<const Vec2>& origin, double angle, double max_range) const;
  // One ray per angle (rad, world frame) from the same origin; out[i] as raycast(). out must
  // have angles.size() elements.
  void raycast_fan(const Eigen::Ref<const Vec2>& origin,
                   const Eigen::Ref<const Eigen::VectorXd>& angles, double max_range,
                   Eigen::Ref<Eigen::VectorXd> out) const;

  // Distance, m, from p to the nearest solid thing, capped at search_radius; 0 inside solid.
  double clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const;
  // Whether a disc of the given radius (m) centred at p touches no solid space (touching at
  // exactly the radius counts as free).
  bool is_free(const Eigen::Ref<const Vec2>& p, double radius) const;
  // Whether the point p itself is solid.
  bool is_solid(const Eigen::Ref<const Vec2>& p) const;

  // Add an obstacle, or replace the one with the same id. Throws std::invalid_argument for a
  // non-finite or non-positive size.
  void add_obstacle(const TemporaryObstacle& obstacle);
  // Remove the obstacle with this id; false when there was none.
  bool remove_obstacle(std::uint32_t id);
  void clear_obstacles();
  const std::vector<TemporaryObstacle>& obstacles() const { return obstacles_; }

 private:
  RayHit static_raycast(const Eigen::Ref<const Vec2>& origin, double angle,
                        double max_range) const;
  double static_clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const;
  bool static_solid(const Eigen::Ref<const Vec2>& p) const;
  double obstacle_entry(double ox, double oy, double dx, double dy) const;

  std::variant<GridWorld, PolygonWorld> static_;
  std::vector<TemporaryObstacle> obstacles_;
  std::vector<CompiledObstacle> compiled_;  // parallel to obstacles_
};

}  // namespace situated::geometry
