#include "situated/mapgen/free_space.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "situated/geometry/distance_transform.hpp"

namespace situated::mapgen {
namespace {

// GridWorld's default occupied threshold: values from 65 (and unknown, -1) are solid.
constexpr int kSolidFrom = 65;

// The grid with a one-cell ring around it, as a mask: 1 where solid (the ring is solid).
struct Padded {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> solid;
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); }
};

Padded pad_solid(const geometry::OccupancyGrid& grid) {
  Padded p{grid.width + 2, grid.height + 2, {}};
  p.solid.assign(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height), 1);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.at(x, y);
      p.solid[p.index(x + 1, y + 1)] = (v < 0 || v >= kSolidFrom) ? 1 : 0;
    }
  return p;
}

// Number of 4-connected regions of the cells where mask is non-zero (breadth-first fill).
int count_regions(const std::vector<std::uint8_t>& mask, int width) {
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::vector<std::size_t> queue;
  int regions = 0;
  const std::size_t w = static_cast<std::size_t>(width);
  for (std::size_t start = 0; start < mask.size(); ++start) {
    if (!mask[start] || seen[start]) continue;
    ++regions;
    queue.assign(1, start);
    seen[start] = 1;
    while (!queue.empty()) {
      const std::size_t i = queue.back();
      queue.pop_back();
      const std::size_t x = i % w;
      const std::size_t next[4] = {i - 1, i + 1, i - w, i + w};
      const bool inside[4] = {x > 0, x + 1 < w, i >= w, i + w < mask.size()};
      for (int k = 0; k < 4; ++k)
        if (inside[k] && mask[next[k]] && !seen[next[k]]) {
          seen[next[k]] = 1;
          queue.push_back(next[k]);
        }
    }
  }
  return regions;
}

}  // namespace

FreeSpaceReport check_free_space(const geometry::OccupancyGrid& grid, double min_width_m) {
  FreeSpaceReport r;
  const Padded p = pad_solid(grid);
  std::vector<std::uint8_t> free_mask(p.solid.size());
  for (std::size_t i = 0; i < p.solid.size(); ++i) free_mask[i] = p.solid[i] ? 0 : 1;
  // A disc of diameter W fits at a cell when its centre is W/2 from every solid centre (squared, in cells).
  const double half = 0.5 * min_width_m / grid.resolution;
  const double wide_sq = half * half;
  const std::vector<double> to_solid = geometry::squared_distance_transform(p.solid, p.width, p.height);
  std::vector<std::uint8_t> wide(p.solid.size(), 0);
  for (std::size_t i = 0; i < p.solid.size(); ++i) {
    r.free_cells += free_mask[i];
    wide[i] = free_mask[i] && to_solid[i] >= wide_sq - 1e-9 ? 1 : 0;
    r.wide_cells += wide[i];
  }
  r.regions = count_regions(free_mask, p.width);
  r.wide_regions = count_regions(wide, p.width);
  // A free cell in a square corner of a gap W wide is W/2 * sqrt(2) from the nearest wide cell.
  const std::vector<double> to_wide = geometry::squared_distance_transform(wide, p.width, p.height);
  for (std::size_t i = 0; i < p.solid.size(); ++i)
    if (free_mask[i] && to_wide[i] > 2.0 * wide_sq + 1e-9) ++r.narrow_cells;
  return r;
}

}  // namespace situated::mapgen
