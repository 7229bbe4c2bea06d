// Simple polygon helpers. A polygon is a 2 x N matrix whose columns are its vertices (m), closed
// implicitly (the last vertex connects to the first), either winding.
#pragma once

#include "situated/geometry/types.hpp"

#include <Eigen/Core>

namespace situated::geometry {

using Polygon = Eigen::Matrix2Xd;

// A wall segment from a to b.
struct Segment {
  Vec2 a = Vec2::Zero();  // m
  Vec2 b = Vec2::Zero();  // m
};

// Signed area, m^2: positive for counter-clockwise vertex order.
double signed_area(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon);

// Whether p is strictly inside or on the polygon (even-odd rule; points on an edge may go
// either way).
bool point_in_polygon(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon,
                      const Eigen::Ref<const Vec2>& p);

// Distance, m, from p to the segment a-b.
double point_segment_distance(const Eigen::Ref<const Vec2>& p, const Eigen::Ref<const Vec2>& a,
                              const Eigen::Ref<const Vec2>& b);

// Distance, m, from p to the polygon's outline.
double point_polygon_boundary_distance(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon,
                                       const Eigen::Ref<const Vec2>& p);

// Whether two closed segments intersect or touch.
bool segments_intersect(const Eigen::Ref<const Vec2>& a0, const Eigen::Ref<const Vec2>& a1,
                        const Eigen::Ref<const Vec2>& b0, const Eigen::Ref<const Vec2>& b1);

// Whether the polygon is simple: no two non-adjacent edges touch, no zero-length edge.
bool is_simple_polygon(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon);

// Axis-aligned box around the vertices.
Bounds polygon_bounds(const Eigen::Ref<const Eigen::Matrix2Xd>& polygon);

}  // namespace situated::geometry
