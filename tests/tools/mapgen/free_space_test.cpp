// check_free_space on hand-made grids: connected or not, wide enough or not.
#include <gtest/gtest.h>

#include "situated/geometry/occupancy_grid.hpp"
#include "situated/mapgen/free_space.hpp"

namespace situated::mapgen {
namespace {

using geometry::kCellFree;
using geometry::kCellOccupied;

// A solid grid of w x h cells (0.05 m) with the box [x0, x1) x [y0, y1) set free.
geometry::OccupancyGrid solid_grid(int w, int h) { return geometry::make_grid(w, h, 0.05, kCellOccupied); }

void set_box(geometry::OccupancyGrid& g, int x0, int y0, int x1, int y1, std::int8_t v) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) g.at(x, y) = v;
}

// Two 2 x 2 m rooms joined by a corridor `width` cells wide and 1 m long.
geometry::OccupancyGrid two_rooms(int corridor_cells) {
  geometry::OccupancyGrid g = solid_grid(110, 50);
  set_box(g, 2, 2, 42, 42, kCellFree);
  set_box(g, 62, 2, 102, 42, kCellFree);
  set_box(g, 42, 10, 62, 10 + corridor_cells, kCellFree);
  return g;
}

TEST(mapgen_free_space, RoomsJoinedByAWideCorridorPass) {
  const FreeSpaceReport r = check_free_space(two_rooms(16), 0.8);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.wide_regions, 1);
  EXPECT_EQ(r.narrow_cells, 0);
  EXPECT_EQ(r.free_cells, 2 * 40 * 40 + 20 * 16);
  EXPECT_TRUE(r.ok());
}

TEST(mapgen_free_space, ANarrowCorridorFails) {
  // 0.6 m: connected, but no 0.8 m disc passes, and its cells are far from where one fits.
  const FreeSpaceReport r = check_free_space(two_rooms(12), 0.8);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.wide_regions, 2);
  EXPECT_GT(r.narrow_cells, 0);
  EXPECT_FALSE(r.ok());
  // One cell less than 0.8 m still passes (distances are between cell centres).
  EXPECT_TRUE(check_free_space(two_rooms(15), 0.8).ok());
  EXPECT_FALSE(check_free_space(two_rooms(14), 0.8).ok());
}

TEST(mapgen_free_space, SeparateRoomsFail) {
  const FreeSpaceReport r = check_free_space(two_rooms(0), 0.8);
  EXPECT_EQ(r.regions, 2);
  EXPECT_FALSE(r.ok());
}

TEST(mapgen_free_space, ANarrowSlotBesideARoomFails) {
  // A slot 0.3 m wide and 0.6 m deep off a room: connected, but too narrow for the robot.
  geometry::OccupancyGrid g = solid_grid(60, 70);
  set_box(g, 2, 2, 42, 42, kCellFree);
  set_box(g, 20, 42, 26, 54, kCellFree);
  const FreeSpaceReport r = check_free_space(g, 0.8);
  EXPECT_EQ(r.regions, 1);
  EXPECT_GT(r.narrow_cells, 0);
  EXPECT_FALSE(r.ok());
}

TEST(mapgen_free_space, AnEmptyGridFails) {
  EXPECT_FALSE(check_free_space(solid_grid(20, 20), 0.8).ok());
  // Unknown cells are solid too.
  EXPECT_EQ(check_free_space(geometry::make_grid(20, 20, 0.05, geometry::kCellUnknown), 0.8).free_cells, 0);
}

}  // namespace
}  // namespace situated::mapgen
