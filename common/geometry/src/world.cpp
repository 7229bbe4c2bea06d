#include "situated/geometry/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace situated::geometry {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

World::World(GridWorld grid) : static_(std::move(grid)) {}
World::World(PolygonWorld polygons) : static_(std::move(polygons)) {}

World World::from_grid(OccupancyGrid grid, const GridWorldConfig& config) {
  return World(GridWorld(std::move(grid), config));
}

Bounds World::bounds() const {
  return std::visit([](const auto& s) { return s.bounds(); }, static_);
}

RayHit World::static_raycast(const Eigen::Ref<const Vec2>& origin, double angle,
                             double max_range) const {
  if (const GridWorld* g = std::get_if<GridWorld>(&static_)) return g->raycast(origin, angle, max_range);
  return std::get<PolygonWorld>(static_).raycast(origin, angle, max_range);
}

double World::static_clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const {
  if (const GridWorld* g = std::get_if<GridWorld>(&static_)) return g->clearance(p, search_radius);
  return std::get<PolygonWorld>(static_).clearance(p, search_radius);
}

bool World::static_solid(const Eigen::Ref<const Vec2>& p) const {
  if (const GridWorld* g = std::get_if<GridWorld>(&static_)) return g->is_solid(p);
  return std::get<PolygonWorld>(static_).is_solid(p);
}

double World::obstacle_entry(double ox, double oy, double dx, double dy) const {
  double t = kInf;
  for (const CompiledObstacle& o : compiled_) t = std::min(t, obstacle_ray_entry(o, ox, oy, dx, dy));
  return t;
}

RayHit World::raycast_hit(const Eigen::Ref<const Vec2>& origin, double angle,
                          double max_range) const {
  if (compiled_.empty()) return static_raycast(origin, angle, max_range);
  // Nearest obstacle first; the static map then only needs searching up to it.
  const double t_obstacle = obstacle_entry(origin.x(), origin.y(), std::cos(angle), std::sin(angle));
  if (t_obstacle <= max_range) {
    const RayHit s = static_raycast(origin, angle, t_obstacle);
    if (s.hit) return s;
    return RayHit{t_obstacle, true};
  }
  return static_raycast(origin, angle, max_range);
}

void World::raycast_fan(const Eigen::Ref<const Vec2>& origin,
                        const Eigen::Ref<const Eigen::VectorXd>& angles, double max_range,
                        Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != angles.size()) {
    throw std::invalid_argument("World::raycast_fan: out and angles differ in size");
  }
  for (Eigen::Index i = 0; i < angles.size(); ++i) out[i] = raycast(origin, angles[i], max_range);
}

double World::clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const {
  double best = static_clearance(p, search_radius);
  for (const CompiledObstacle& o : compiled_) {
    if (best <= 0.0) break;
    best = std::min(best, obstacle_distance(o, p.x(), p.y()));
  }
  return best;
}

bool World::is_solid(const Eigen::Ref<const Vec2>& p) const {
  if (static_solid(p)) return true;
  for (const CompiledObstacle& o : compiled_) {
    if (obstacle_distance(o, p.x(), p.y()) <= 0.0) return true;
  }
  return false;
}

bool World::is_free(const Eigen::Ref<const Vec2>& p, double radius) const {
  if (!(radius > 0.0)) return !is_solid(p);
  // clearance() is 0 inside solid space, so this also rejects solid centres.
  return clearance(p, radius) >= radius;
}

void World::add_obstacle(const TemporaryObstacle& obstacle) {
  validate_obstacle(obstacle);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].id == obstacle.id) {
      obstacles_[i] = obstacle;
      compiled_[i] = compile_obstacle(obstacle);
      return;
    }
  }
  obstacles_.push_back(obstacle);
  compiled_.push_back(compile_obstacle(obstacle));
}

bool World::remove_obstacle(std::uint32_t id) {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].id == id) {
      obstacles_.erase(obstacles_.begin() + static_cast<std::ptrdiff_t>(i));
      compiled_.erase(compiled_.begin() + static_cast<std::ptrdiff_t>(i));
      return true;
    }
  }
  return false;
}

void World::clear_obstacles() {
  obstacles_.clear();
  compiled_.clear();
}

}  // namespace situated::geometry
