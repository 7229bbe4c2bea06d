#pragma once
// Checks of a grid's free space: one connected region, and wide enough everywhere.
#include "situated/geometry/occupancy_grid.hpp"

namespace situated::mapgen {

// Cells count as free when their value is 0..64 (GridWorld's default threshold 65); everything
// outside the grid is solid. Distances are between cell centres, as GridWorld's distance
// transform measures them.
struct FreeSpaceReport {
  int free_cells = 0;
  int regions = 0;        // 4-connected regions of free cells
  int wide_cells = 0;     // free cells at least min_width/2 from every solid cell: a disc of
                          // diameter min_width (less one cell) centred there touches nothing
  int wide_regions = 0;   // 4-connected regions of wide cells
  int narrow_cells = 0;   // free cells farther than min_width/2 * sqrt(2) from every wide cell:
                          // in a gap narrower than min_width (a square corner's cells are within)
  bool ok() const { return free_cells > 0 && regions == 1 && wide_regions == 1 && narrow_cells == 0; }
};

FreeSpaceReport check_free_space(const geometry::OccupancyGrid& grid, double min_width_m);

}  // namespace situated::mapgen
