#pragma once
// The lattice of a generated map (private to the library): street lines and blocks per axis,
// which street segments are kept, and boxes of cells.
#include <cstdint>
#include <vector>

#include "situated/core/random.hpp"
#include "situated/geometry/occupancy_grid.hpp"
#include "situated/mapgen/mapgen.hpp"

namespace situated::mapgen::detail {

// A half-open box of cells [x0, x1) x [y0, y1).
struct CellRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// Sets every cell of r inside the grid to v.
void fill(geometry::OccupancyGrid& grid, const CellRect& r, std::int8_t v);
// Whether r lies inside the grid and every cell of it holds v.
bool all_are(const geometry::OccupancyGrid& grid, const CellRect& r, std::int8_t v);

// The nearest whole number of cells to m metres, at least 1.
int to_cells(double m, double resolution);
// A whole number of cells uniform over [lo_m, hi_m] (at least the cell count of lo_m).
int draw_cells(Rng& rng, double lo_m, double hi_m, double resolution);
// Uniform in lo..hi (inclusive); lo when hi < lo.
int draw_int(Rng& rng, int lo, int hi);

// One axis: street line k spans [line_start[k], +line_width[k]), block k the cells after it.
struct Axis {
  std::vector<int> line_start, line_width;  // blocks + 1 street lines
  std::vector<int> block_start, block_size; // blocks
  int total = 0;                            // cells, the border on both ends included
};
Axis draw_axis(Rng& rng, int blocks, const MapgenConfig& cfg);

// A street segment between two neighbouring nodes of the lattice.
struct Segment {
  bool along_x = true;  // (i, j)-(i+1, j); else (i, j)-(i, j+1)
  int i = 0, j = 0;
};

struct Layout {
  Axis x, y;
  std::vector<Segment> kept;            // the street segments that are free space
  std::vector<int> degree;              // per node (i, j), index j * nodes_x + i: kept segments at it
  std::vector<std::uint8_t> turns;      // per node: 1 when it has both an along-x and an along-y segment
  int nodes_x() const { return static_cast<int>(x.line_start.size()); }
  int nodes_y() const { return static_cast<int>(y.line_start.size()); }
  CellRect node(int i, int j) const;
  CellRect block(int i, int j) const;
  CellRect segment(const Segment& s) const;
  // Whether the segment (along_x, i, j) is kept.
  bool has(bool along_x, int i, int j) const;
};

// Lines and blocks drawn per axis; a random spanning tree of the street lattice plus each other
// segment with cfg.loop_probability.
Layout draw_layout(Rng& rng, const MapgenConfig& cfg);

}  // namespace situated::mapgen::detail
