// Checks of generated grids written apart from the library's own (free_space.hpp), and a
// temporary directory.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../common/workspace/test_files.hpp"
#include "situated/geometry/occupancy_grid.hpp"

namespace situated::mapgen::test {

// The 4-connected regions of the cells for which `member(x, y)` holds: their sizes, and whether
// each touches the grid's edge.
struct Regions {
  std::vector<int> sizes;
  std::vector<bool> touches_edge;
};

template <typename Member>
Regions regions_of(const geometry::OccupancyGrid& g, Member member) {
  Regions r;
  std::vector<int> label(g.data.size(), -1);
  std::vector<geometry::CellIndex> stack;
  for (int y0 = 0; y0 < g.height; ++y0)
    for (int x0 = 0; x0 < g.width; ++x0) {
      if (!member(x0, y0) || label[g.index(x0, y0)] >= 0) continue;
      const int id = static_cast<int>(r.sizes.size());
      r.sizes.push_back(0);
      r.touches_edge.push_back(false);
      stack.assign(1, {x0, y0});
      label[g.index(x0, y0)] = id;
      while (!stack.empty()) {
        const geometry::CellIndex c = stack.back();
        stack.pop_back();
        ++r.sizes.back();
        if (c.x == 0 || c.y == 0 || c.x == g.width - 1 || c.y == g.height - 1) r.touches_edge.back() = true;
        const geometry::CellIndex next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
        for (const geometry::CellIndex& n : next)
          if (g.in_bounds(n.x, n.y) && member(n.x, n.y) && label[g.index(n.x, n.y)] < 0) {
            label[g.index(n.x, n.y)] = id;
            stack.push_back(n);
          }
      }
    }
  return r;
}

inline bool is_free(const geometry::OccupancyGrid& g, int x, int y) { return g.at(x, y) == geometry::kCellFree; }

// A fresh directory under the system temp dir, removed with everything in it on destruction.
using workspace::test::TempDir;

}  // namespace situated::mapgen::test
