#include "situated/workspace/workspace.hpp"

#include "test_files.hpp"
#include "workspace.pb.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <functional>

namespace situated::workspace {
namespace {

using test::TempDir;

const char* kRoom = R"(
name: "box-room"
description: "a 4 x 3 m room with one pillar"
boundary {
  vertices { x: 0 y: 0 } vertices { x: 4 y: 0 } vertices { x: 4 y: 3 } vertices { x: 0 y: 3 }
}
obstacles {
  vertices { x: 2 y: 1 } vertices { x: 2.5 y: 1 } vertices { x: 2.5 y: 2 } vertices { x: 2 y: 2 }
}
start { x: 1 y: 1.5 theta: 0.25 }
)";

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected a WorkspaceError mentioning " << parts.front();
  } catch (const WorkspaceError& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(WorkspacePolygon, Loads) {
  TempDir dir;
  const std::string path = dir.write("room.workspace.txtpb", kRoom);
  const Workspace ws = load_workspace(path);
  EXPECT_EQ(ws.name, "box-room");
  EXPECT_EQ(ws.description, "a 4 x 3 m room with one pillar");
  EXPECT_EQ(ws.source_path, path);
  ASSERT_TRUE(ws.start.has_value());
  EXPECT_DOUBLE_EQ(ws.start->x, 1.0);
  EXPECT_DOUBLE_EQ(ws.start->y, 1.5);
  EXPECT_DOUBLE_EQ(ws.start->theta, 0.25);
  ASSERT_TRUE(ws.world.is_polygons());
  EXPECT_EQ(ws.world.polygons()->segments().size(), 8u);
  EXPECT_NEAR(ws.world.raycast(geometry::Vec2(1.0, 1.5), 0.0, 10.0), 1.0, 1e-12);
}

TEST(WorkspacePolygon, NameDefaultsToTheFileName) {
  TempDir dir;
  std::string text = kRoom;
  text.replace(text.find("name: \"box-room\""), 16, "");
  const Workspace ws = load_workspace(dir.write("attic.workspace.txtpb", text));
  EXPECT_EQ(ws.name, "attic");
}

TEST(WorkspacePolygon, OccupancyJson) {
  TempDir dir;
  const Workspace ws = load_workspace(dir.write("room.workspace.txtpb", kRoom));
  const nlohmann::json j = occupancy_json(ws, 0.1);
  // 4 x 3 m plus two 0.1 m cells of margin on each side.
  EXPECT_EQ(j["width"], 44);
  EXPECT_EQ(j["height"], 34);
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.1);
  ASSERT_EQ(j["origin"].size(), 3u);
  EXPECT_NEAR(j["origin"][0].get<double>(), -0.2, 1e-12);
  EXPECT_NEAR(j["origin"][1].get<double>(), -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(j["origin"][2].get<double>(), 0.0);
  ASSERT_EQ(j["data"].size(), 44u * 34u);
  int free = 0, occupied = 0;
  for (const auto& v : j["data"]) {
    if (v == 0) ++free;
    else if (v == 100) ++occupied;
    else ADD_FAILURE() << "unexpected cell " << v;
  }
  EXPECT_EQ(free, 40 * 30 - 5 * 10);
  EXPECT_EQ(occupied, 44 * 34 - free);
  // Row-major from the lower-left: the first row is margin, a cell of row 12 in the room is free.
  EXPECT_EQ(j["data"][0], 100);
  EXPECT_EQ(j["data"][12 * 44 + 5], 0);
  EXPECT_THROW(occupancy_json(ws, 0.0), WorkspaceError);
}

struct BadCase {
  const char* name;
  std::string text;
  std::vector<std::string> parts;
};

std::string with(const std::string& from, const std::string& to) {
  std::string s = kRoom;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(WorkspacePolygon, MalformedFilesNameTheField) {
  TempDir dir;
  const std::string boundary =
      "boundary {\n  vertices { x: 0 y: 0 } vertices { x: 4 y: 0 } vertices { x: 4 y: 3 } vertices { x: 0 y: 3 }\n}";
  const std::vector<BadCase> cases = {
      {"two vertices", with(boundary, "boundary { vertices { x: 0 y: 0 } vertices { x: 4 y: 0 } }"),
       {"field `boundary`", "at least 3 vertices, has 2"}},
      {"no boundary", with(boundary, ""), {"field `boundary`", "missing"}},
      {"nan vertex", with("vertices { x: 4 y: 3 }", "vertices { x: nan y: 3 }"),
       {"field `boundary.vertices[2]`", "finite"}},
      {"crossing edges", with(boundary, "boundary { vertices { x: 0 y: 0 } vertices { x: 4 y: 3 } vertices { x: 4 y: 0 } vertices { x: 0 y: 3 } }"),
       {"field `boundary`", "simple"}},
      {"obstacle outside", with("vertices { x: 2.5 y: 2 }", "vertices { x: 4.5 y: 2 }"),
       {"field `obstacles[0].vertices[2]`", "outside the boundary"}},
      {"obstacle two vertices", with("vertices { x: 2.5 y: 2 } vertices { x: 2 y: 2 }", ""),
       {"field `obstacles[0]`", "at least 3"}},
      {"start in a wall", with("start { x: 1 y: 1.5", "start { x: 2.2 y: 1.5"),
       {"field `start`", "inside a wall"}},
      {"start outside", with("start { x: 1 y: 1.5", "start { x: 5 y: 1.5"), {"field `start`", "inside a wall"}},
      {"start too close", with("start { x: 1 y: 1.5", "start { x: 0.1 y: 1.5"),
       {"field `start`", "0.100 m from a wall", "0.200 m"}},
      {"start missing", with("start { x: 1 y: 1.5 theta: 0.25 }", ""), {"field `start`", "missing"}},
      {"start infinite", with("theta: 0.25", "theta: inf"), {"field `start`", "finite"}},
      {"unknown field", with("name: \"box-room\"", "nmae: \"box-room\""), {":2:", "nmae"}},
      {"syntax", with("start { x: 1", "start { x: "), {"start"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write("bad.workspace.txtpb", c.text);
    std::vector<std::string> parts = c.parts;
    parts.push_back(path);
    expect_error([&] { load_workspace(path); }, parts);
  }
  expect_error([&] { load_workspace(dir.file("absent.workspace.txtpb")); }, {"absent.workspace.txtpb", "cannot open"});
  expect_error([&] { load_workspace(dir.write("room.json", "{}")); }, {"room.json", "unknown workspace type"});
}

TEST(WorkspacePolygon, StartClearanceIsConfigurable) {
  TempDir dir;
  const std::string path = dir.write("close.workspace.txtpb", with("start { x: 1 y: 1.5", "start { x: 0.15 y: 1.5"));
  EXPECT_THROW(load_workspace(path), WorkspaceError);
  WorkspaceLoadConfig lenient = workspace_load_config_defaults();
  lenient.start_clearance_m = 0.1;
  EXPECT_NO_THROW(load_workspace(path, lenient));
}

TEST(WorkspacePolygon, FromProto) {
  proto::Workspace m;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {3.0, 0.0}, {3.0, 3.0}, {0.0, 3.0}}) {
    proto::Point2* v = m.mutable_boundary()->add_vertices();
    v->set_x(x);
    v->set_y(y);
  }
  m.mutable_start()->set_x(1.5);
  m.mutable_start()->set_y(1.5);
  const Workspace ws = workspace_from_proto(m, "memory");
  EXPECT_EQ(ws.name, "memory");
  EXPECT_TRUE(ws.world.is_free(geometry::Vec2(1.5, 1.5), 1.0));
}

TEST(WorkspaceResolve, NamesAndPaths) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "a");
  std::filesystem::create_directories(dir.path() / "b");
  const std::string room = dir.write("a/room.workspace.txtpb", kRoom);
  const std::string map = dir.write("b/map.yaml", "image: x.pgm\n");
  dir.write("b/room.yaml", "image: x.pgm\n");
  const std::vector<std::filesystem::path> dirs = {dir.path() / "a", dir.path() / "b"};
  EXPECT_EQ(resolve_workspace("room", dirs), std::filesystem::path(room));  // first directory wins
  EXPECT_EQ(resolve_workspace("map", dirs), std::filesystem::path(map));
  EXPECT_EQ(resolve_workspace(map, {}), std::filesystem::path(map));  // an existing path as given
  EXPECT_EQ(list_workspaces(dirs), (std::vector<std::string>{"map", "room"}));
  expect_error([&] { resolve_workspace("cellar", dirs); },
               {"workspace 'cellar' not found", "cellar.workspace.txtpb", "available: map room"});
  expect_error([&] { resolve_workspace("no/such/file.yaml", dirs); }, {"no/such/file.yaml"});
}

TEST(WorkspaceResolve, DefaultSearchDirsFindTheShippedWorkspaces) {
  const std::vector<std::filesystem::path> dirs = default_search_dirs();
  ASSERT_FALSE(dirs.empty());
  const std::filesystem::path p = resolve_workspace("paper-room", dirs);
  EXPECT_EQ(p.filename(), "paper-room.workspace.txtpb");
  EXPECT_TRUE(std::filesystem::equivalent(
      p, std::filesystem::path(SITUATED_SOURCE_DIR) / "deploy/workspaces/paper-room.workspace.txtpb"));
}

}  // namespace
}  // namespace situated::workspace
