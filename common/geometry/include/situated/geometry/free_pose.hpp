// Picking a collision-free start pose in a world.
#pragma once

#include "situated/geometry/types.hpp"
#include "situated/geometry/world.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace situated::geometry {

enum class HeadingChoice {
  kMostOpen,  // toward the longest (smoothed) range seen from the position
  kRandom,    // uniform in [-pi, pi) from the seed
};

struct FreePoseConfig {
  double clearance_m = 0.0;             // m, minimum distance from the position to anything solid
  std::uint64_t seed = 0;               // same seed, same world -> same pose
  HeadingChoice heading = HeadingChoice::kMostOpen;
  double lattice_spacing_m = 0.0;       // m, spacing of candidate positions; 0 = automatic
  std::size_t max_lattice_points = 0;   // the spacing grows to keep the lattice at most this big
  int heading_rays = 0;                 // rays cast around the position for kMostOpen
  double heading_range_m = 0.0;         // m, range of those rays
  int heading_smoothing_rays = 0;       // rays on each side averaged with each ray for kMostOpen
};

// clearance 0.25 m: the paper's robot radius (~0.2 m) plus 5 cm.
// Automatic spacing: the grid resolution for grid worlds, clearance/2 (at least 1 cm) for polygon
// worlds, so a corridor the robot fits through keeps several lattice points across.
// max_lattice_points 4e6: a few hundred ms of clearance queries at worst.
// heading: 72 rays (5 degrees apart) of 5 m (the range finder's maximum), smoothed over +-2 rays.
FreePoseConfig free_pose_config_defaults();

// Candidate positions on a lattice and their connected components (4-neighbour connectivity)
// among the lattice points with the required clearance.
struct FreeRegions {
  Vec2 origin = Vec2::Zero();  // m, world position of lattice point (0, 0)
  double spacing = 0.0;        // m
  int nx = 0;                  // points along x
  int ny = 0;                  // points along y
  std::vector<int> label;      // nx * ny, row-major from (0, 0); -1 = not free, else the region
  std::vector<std::size_t> region_sizes;  // points per region, largest first (region 0)

  Vec2 point(int i, int j) const {
    return origin + Vec2(static_cast<double>(i) * spacing, static_cast<double>(j) * spacing);
  }
  // The region of the lattice point nearest to p; -1 when not free or off the lattice.
  int region_at(const Eigen::Ref<const Vec2>& p) const;
};

// Regions of a lattice over world.bounds() with the given spacing (m); clearance in m. Regions are
// numbered by size, largest first, ties by their first lattice point.
FreeRegions free_regions(const World& world, double clearance_m, double spacing_m);

// A pose at a lattice point of the largest free region, chosen uniformly from the seed (a
// mt19937_64 stream, reproducible across platforms), with the heading per config.heading.
// Throws std::runtime_error when no position has the required clearance and
// std::invalid_argument for a bad config.
Pose2 pick_free_pose(const World& world, const FreePoseConfig& config);
// Shorthand with the other settings at their defaults.
Pose2 pick_free_pose(const World& world, double clearance_m, std::uint64_t seed);

}  // namespace situated::geometry
