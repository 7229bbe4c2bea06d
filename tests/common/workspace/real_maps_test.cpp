// The real maps in tests/data/maps (made by others with map_saver) and the workspaces shipped in
// deploy/workspaces.
#include "situated/geometry/free_pose.hpp"
#include "situated/workspace/map_server.hpp"
#include "situated/workspace/workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace situated::workspace {
namespace {

const std::string kMaps = SITUATED_SOURCE_DIR "/tests/data/maps";
const std::string kWorkspaces = SITUATED_SOURCE_DIR "/deploy/workspaces";

std::map<int, std::size_t> histogram(const geometry::OccupancyGrid& g) {
  std::map<int, std::size_t> h;
  for (std::int8_t v : g.data) ++h[v];
  return h;
}

TEST(WorkspaceRealMaps, Turtlebot3World) {
  const Workspace ws = load_workspace(kMaps + "/turtlebot3_world.yaml");
  ASSERT_TRUE(ws.world.is_grid());
  const geometry::OccupancyGrid& g = ws.world.grid()->grid();
  EXPECT_EQ(g.width, 384);
  EXPECT_EQ(g.height, 384);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.origin.x, -10.0);
  EXPECT_DOUBLE_EQ(g.origin.y, -10.0);
  EXPECT_DOUBLE_EQ(g.origin.theta, 0.0);
  // The PGM holds 205 (unknown), 254 (free) and 0 (occupied) pixels: 138722 / 7939 / 795. With
  // free_thresh 0.196, 205 gives occ 0.19608 -> unknown.
  const auto h = histogram(g);
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h.at(-1), 138722u);
  EXPECT_EQ(h.at(0), 7939u);
  EXPECT_EQ(h.at(100), 795u);
}

TEST(WorkspaceRealMaps, Turtlebot3FreePoseIsInsideTheArena) {
  const Workspace ws = load_workspace(kMaps + "/turtlebot3_world.yaml");
  for (std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    const geometry::Pose2 p = geometry::pick_free_pose(ws.world, 0.25, seed);
    SCOPED_TRACE(seed);
    // The hexagonal arena spans about x -2.9..2.7, y -2.6..2.6.
    EXPECT_GT(p.x, -3.0);
    EXPECT_LT(p.x, 2.8);
    EXPECT_GT(p.y, -2.7);
    EXPECT_LT(p.y, 2.7);
    EXPECT_TRUE(ws.world.is_free(p.position(), 0.25));
    // Enclosed: rays in every direction meet a wall within the arena's size.
    for (int k = 0; k < 36; ++k) {
      EXPECT_TRUE(ws.world.raycast_hit(p.position(), k * std::numbers::pi / 18, 6.5).hit);
    }
  }
  EXPECT_EQ(geometry::pick_free_pose(ws.world, 0.25, 7).x, geometry::pick_free_pose(ws.world, 0.25, 7).x);
}

TEST(WorkspaceRealMaps, Depot) {
  const Workspace ws = load_workspace(kMaps + "/depot.yaml");
  const geometry::OccupancyGrid& g = ws.world.grid()->grid();
  EXPECT_EQ(g.width, 604);
  EXPECT_EQ(g.height, 307);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.origin.x, 0.0);
  EXPECT_DOUBLE_EQ(g.origin.y, 0.0);
  // Pixels: 254 x 170587, 205 x 8894, 0 x 5947. This map's free_thresh is 0.25, and 205 gives
  // occ 0.196 < 0.25, so map_io makes those pixels free too: no unknown cells at all.
  const auto h = histogram(g);
  EXPECT_EQ(h.count(-1), 0u);
  EXPECT_EQ(h.at(0), 170587u + 8894u);
  EXPECT_EQ(h.at(100), 5947u);
  const geometry::Pose2 p = geometry::pick_free_pose(ws.world, 0.25, 5);
  EXPECT_TRUE(ws.world.is_free(p.position(), 0.25));
  EXPECT_GT(p.x, 0.0);
  EXPECT_LT(p.x, 604 * 0.05);
}

TEST(WorkspaceShipped, LoadWithFreeStartsAndConnectedFreeSpace) {
  const std::vector<std::string> names = list_workspaces({kWorkspaces});
  for (const char* required : {"paper-room", "t-maze", "loop-corridors"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Workspace ws = load_workspace(resolve_workspace(name, {kWorkspaces}).string());
    EXPECT_EQ(ws.name, name);
    EXPECT_FALSE(ws.description.empty());
    ASSERT_TRUE(ws.start.has_value());
    // The robot (radius 0.2 m) starts with room to spare.
    EXPECT_TRUE(ws.world.is_free(ws.start->position(), 0.3));
    // A 0.4 m robot can reach everything: one region at 0.2 m clearance, and corridors at least
    // 0.9 m wide keep a 0.45 m clearance line through the loops (dead ends are 0.7 m: 0.35 m).
    const geometry::FreeRegions r = geometry::free_regions(ws.world, 0.2, 0.05);
    EXPECT_EQ(r.region_sizes.size(), 1u);
    EXPECT_EQ(r.region_at(ws.start->position()), 0);
    const geometry::FreeRegions dead_ends = geometry::free_regions(ws.world, 0.34, 0.05);
    EXPECT_EQ(dead_ends.region_sizes.size(), 1u) << "a dead end narrower than 0.68 m";
  }
}

}  // namespace
}  // namespace situated::workspace
