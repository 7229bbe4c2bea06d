#include "situated/geometry/free_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace situated::geometry {
namespace {

// Lattice point counts within this fraction of a whole number are not rounded up (see
// rasterize).
constexpr double kCountSlack = 1e-9;

// Automatic spacing for polygon worlds never goes below this, m.
constexpr double kMinAutoSpacing = 0.01;

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f m", v);
  return buf;
}

int lattice_count(double extent, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(extent / spacing - kCountSlack)));
}

}  // namespace

FreePoseConfig free_pose_config_defaults() {
  FreePoseConfig c;
  c.clearance_m = 0.25;
  c.seed = 0;
  c.heading = HeadingChoice::kMostOpen;
  c.lattice_spacing_m = 0.0;
  c.max_lattice_points = 4'000'000;
  c.heading_rays = 72;
  c.heading_range_m = 5.0;
  c.heading_smoothing_rays = 2;
  return c;
}

int FreeRegions::region_at(const Eigen::Ref<const Vec2>& p) const {
  // Nearest lattice point: round the offset from the origin to whole spacings.
  const double fi = std::round((p.x() - origin.x()) / spacing);
  const double fj = std::round((p.y() - origin.y()) / spacing);
  if (!(fi >= 0.0 && fj >= 0.0 && fi < nx && fj < ny)) return -1;
  return label[static_cast<std::size_t>(fj) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(fi)];
}

FreeRegions free_regions(const World& world, double clearance_m, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("free_regions: spacing must be positive and finite");
  }
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    throw std::invalid_argument("free_regions: clearance must be non-negative and finite");
  }
  const Bounds b = world.bounds();
  FreeRegions r;
  r.spacing = spacing_m;
  r.nx = lattice_count(b.width(), spacing_m);
  r.ny = lattice_count(b.height(), spacing_m);
  r.origin = b.min + Vec2::Constant(0.5 * spacing_m);
  const std::size_t nx = static_cast<std::size_t>(r.nx);
  const std::size_t n = nx * static_cast<std::size_t>(r.ny);

  // Free lattice points: -2 marks "free, not yet labelled".
  constexpr int kUnlabelled = -2;
  r.label.assign(n, -1);
  for (int j = 0; j < r.ny; ++j) {
    for (int i = 0; i < r.nx; ++i) {
      if (world.is_free(r.point(i, j), clearance_m)) {
        r.label[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)] = kUnlabelled;
      }
    }
  }

  // 4-connected components by flood fill, numbered in order of their first point.
  std::vector<std::size_t> sizes;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < n; ++start) {
    if (r.label[start] != kUnlabelled) continue;
    const int id = static_cast<int>(sizes.size());
    std::size_t count = 0;
    r.label[start] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      ++count;
      const std::size_t i = k % nx;
      const std::size_t j = k / nx;
      auto visit = [&](std::size_t m) {
        if (r.label[m] == kUnlabelled) {
          r.label[m] = id;
          stack.push_back(m);
        }
      };
      if (i > 0) visit(k - 1);
      if (i + 1 < nx) visit(k + 1);
      if (j > 0) visit(k - nx);
      if (j + 1 < static_cast<std::size_t>(r.ny)) visit(k + nx);
    }
    sizes.push_back(count);
  }

  // Renumber by size, largest first; ties keep first-point order.
  std::vector<int> order(sizes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int c) { return sizes[static_cast<std::size_t>(a)] > sizes[static_cast<std::size_t>(c)]; });
  std::vector<int> rank(sizes.size());
  r.region_sizes.resize(sizes.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    r.region_sizes[k] = sizes[static_cast<std::size_t>(order[k])];
  }
  for (int& l : r.label) {
    if (l >= 0) l = rank[static_cast<std::size_t>(l)];
  }
  return r;
}

Pose2 pick_free_pose(const World& world, const FreePoseConfig& config) {
  if (!(config.clearance_m >= 0.0) || !std::isfinite(config.clearance_m)) {
    throw std::invalid_argument("pick_free_pose: clearance_m must be non-negative and finite");
  }
  if (config.max_lattice_points == 0) {
    throw std::invalid_argument("pick_free_pose: max_lattice_points must be positive");
  }
  if (config.heading == HeadingChoice::kMostOpen &&
      (config.heading_rays < 1 || !(config.heading_range_m > 0.0) || config.heading_smoothing_rays < 0)) {
    throw std::invalid_argument(
        "pick_free_pose: kMostOpen needs heading_rays >= 1, heading_range_m > 0, "
        "heading_smoothing_rays >= 0");
  }

  // Lattice spacing: as configured, else the grid's cells or half the clearance.
  double spacing = config.lattice_spacing_m;
  if (!(spacing > 0.0)) {
    if (const GridWorld* g = world.grid()) spacing = g->grid().resolution;
    else spacing = std::max(kMinAutoSpacing, 0.5 * config.clearance_m);
  }
  const Bounds b = world.bounds();
  // Coarsen until the lattice fits the point budget.
  const double budget = static_cast<double>(config.max_lattice_points);
  while (static_cast<double>(lattice_count(b.width(), spacing)) *
             static_cast<double>(lattice_count(b.height(), spacing)) > budget) {
    spacing *= 1.25;
  }

  const FreeRegions regions = free_regions(world, config.clearance_m, spacing);
  if (regions.region_sizes.empty()) {
    throw std::runtime_error("pick_free_pose: no position with clearance " +
                             metres(config.clearance_m) + " in the world (searched " +
                             std::to_string(regions.nx) + " x " + std::to_string(regions.ny) +
                             " points " + metres(spacing) + " apart)");
  }

  // The k-th point of the largest region, k uniform from the seed (modulo bias < 1e-12).
  std::mt19937_64 rng(config.seed);
  const std::size_t k = static_cast<std::size_t>(rng() % regions.region_sizes[0]);
  std::size_t seen = 0;
  Vec2 position = Vec2::Zero();
  for (std::size_t m = 0; m < regions.label.size(); ++m) {
    if (regions.label[m] != 0) continue;
    if (seen++ == k) {
      const std::size_t nx = static_cast<std::size_t>(regions.nx);
      position = regions.point(static_cast<int>(m % nx), static_cast<int>(m / nx));
      break;
    }
  }

  Pose2 pose{position.x(), position.y(), 0.0};
  if (config.heading == HeadingChoice::kRandom) {
    // 53 random bits -> uniform in [0, 1) -> [-pi, pi).
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    pose.theta = -std::numbers::pi + 2.0 * std::numbers::pi * u;
    return pose;
  }
  // Most open direction: ranges all around, box-smoothed over neighbours, first maximum.
  const int n = config.heading_rays;
  const int s = std::min(config.heading_smoothing_rays, (n - 1) / 2);
  std::vector<double> range(static_cast<std::size_t>(n));
  auto angle_of = [&](int i) { return -std::numbers::pi + 2.0 * std::numbers::pi * i / n; };
  for (int i = 0; i < n; ++i) range[static_cast<std::size_t>(i)] = world.raycast(position, angle_of(i), config.heading_range_m);
  double best = -1.0;
  int best_i = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int o = -s; o <= s; ++o) sum += range[static_cast<std::size_t>(((i + o) % n + n) % n)];
    if (sum > best) {
      best = sum;
      best_i = i;
    }
  }
  pose.theta = angle_of(best_i);
  return pose;
}

Pose2 pick_free_pose(const World& world, double clearance_m, std::uint64_t seed) {
  FreePoseConfig c = free_pose_config_defaults();
  c.clearance_m = clearance_m;
  c.seed = seed;
  return pick_free_pose(world, c);
}

}  // namespace situated::geometry
