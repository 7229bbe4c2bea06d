// A static polygon world: a boundary polygon the robot lives inside, plus solid obstacle
// polygons, reduced to a list of oriented wall segments.
#pragma once

#include "situated/geometry/polygon.hpp"
#include "situated/geometry/types.hpp"

#include <cstdint>
#include <vector>

namespace situated::geometry {

struct PolygonWorldConfig {
  double bucket_size_m = 0.0;         // m, edge of a cell of the segment bucket grid
  int min_segments_for_buckets = 0;   // segments; with fewer, queries test every segment
};

// bucket_size_m 0.5: about 2.5 robot radii (0.2 m), so a collision-check clearance query touches
// a handful of buckets while a 5 m range-finder ray crosses ~10-20.
// min_segments_for_buckets 32: below this a straight loop over all segments (~3.5 ns each per
// ray) is as fast as walking the bucket grid (measured crossover 25-35 segments).
PolygonWorldConfig polygon_world_config_defaults();

// Solid space is everything outside the boundary plus everything inside any obstacle; obstacles
// may overlap each other or the boundary. Segments are stored with free space on their left
// (boundary counter-clockwise, obstacles clockwise).
class PolygonWorld {
 public:
  // Throws std::invalid_argument for a polygon with fewer than 3 vertices, a non-finite
  // coordinate, or zero area.
  PolygonWorld(Polygon boundary, std::vector<Polygon> obstacles,
               const PolygonWorldConfig& config = polygon_world_config_defaults());

  const Polygon& boundary() const { return boundary_; }                // counter-clockwise
  const std::vector<Polygon>& obstacles() const { return obstacles_; }  // clockwise
  const std::vector<Segment>& segments() const { return segments_; }    // free space on the left
  const PolygonWorldConfig& config() const { return config_; }
  bool uses_buckets() const { return use_buckets_; }
  // The box around the boundary and the obstacles.
  Bounds bounds() const { return bounds_; }

  // Distance, m, to the first wall the ray enters from free space. When the first wall crossing
  // within max_range leaves solid space (the origin is inside an obstacle or outside the
  // boundary), the result is {0, hit}. Rays are expected to start in free space.
  RayHit raycast(const Eigen::Ref<const Vec2>& origin, double angle, double max_range) const;

  // Distance, m, from p to the nearest wall, capped at search_radius; 0 inside solid space.
  double clearance(const Eigen::Ref<const Vec2>& p, double search_radius) const;

  // Whether p is outside the boundary or inside an obstacle (non-zero winding rule on the
  // oriented segments: free exactly where the winding number is 1).
  bool is_solid(const Eigen::Ref<const Vec2>& p) const;

 private:
  void build_buckets();
  int winding_all(double px, double py) const;
  int winding_buckets(double px, double py) const;
  void test_segment(std::uint32_t i, double ox, double oy, double dx, double dy, double max_range,
                    double& t_enter, double& t_leave) const;
  RayHit raycast_buckets(double ox, double oy, double dx, double dy, double max_range) const;
  double min_distance_sq_buckets(double px, double py, double best_sq) const;

  Polygon boundary_;
  std::vector<Polygon> obstacles_;
  PolygonWorldConfig config_;
  std::vector<Segment> segments_;
  Bounds bounds_;

  // Segments as structure of arrays: start a, edge e = b - a, 1 / |e|^2.
  std::vector<double> ax_, ay_, ex_, ey_, inv_len_sq_;

  // Bucket grid over bounds_: bucket (i, j) covers [min + i*size, min + (i+1)*size) in x, same
  // in y; bucket_start_[k]..bucket_start_[k+1] index bucket_items_ (segment ids).
  bool use_buckets_ = false;
  int nbx_ = 0;
  int nby_ = 0;
  double bucket_size_ = 0.5;  // m
  double inv_bucket_size_ = 2.0;  // 1/m
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint32_t> bucket_items_;
};

}  // namespace situated::geometry
