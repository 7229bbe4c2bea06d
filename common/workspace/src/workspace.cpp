#include "situated/workspace/workspace.hpp"

#include "situated/geometry/polygon.hpp"
#include "situated/geometry/polygon_world.hpp"
#include "situated/geometry/rasterize.hpp"
#include "situated/workspace/map_server.hpp"
#include "workspace.pb.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace situated::workspace {
namespace {

namespace fs = std::filesystem;
namespace geo = situated::geometry;

// Suffixes resolve_workspace tries after a bare name, in order.
constexpr const char* kWorkspaceSuffixes[] = {".workspace.txtpb", ".yaml", ".yml"};

// Rasterised polygon maps get this many cells of solid margin around the boundary's box.
constexpr double kPolygonMapMarginCells = 2.0;

// An obstacle vertex this close to the boundary (m) counts as on it.
constexpr double kOnBoundaryTolerance = 1e-9;

std::string fmt_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

WorkspaceError field_error(const std::string& file, const std::string& field, const std::string& what) {
  return WorkspaceError(file + ": field `" + field + "`: " + what);
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Collects protobuf text-format parse errors with their positions.
// The first error also quotes its source line, which shows the field being parsed.
class CollectErrors : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectErrors(const std::string& text) : text_(text) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (!first_.empty()) return;
    first_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    std::istringstream lines(text_);
    std::string source;
    for (int i = 0; i <= line && std::getline(lines, source); ++i) {
    }
    const std::size_t begin = source.find_first_not_of(" \t");
    if (begin != std::string::npos) first_ += " in `" + source.substr(begin) + "`";
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  const std::string& first() const { return first_; }

 private:
  const std::string& text_;
  std::string first_;
};

// A polygon from a message, checked: at least 3 finite vertices, simple, non-zero area.
geo::Polygon to_polygon(const proto::Polygon& p, const std::string& file, const std::string& field) {
  if (p.vertices_size() < 3) {
    throw field_error(file, field, "needs at least 3 vertices, has " + std::to_string(p.vertices_size()));
  }
  geo::Polygon out(2, p.vertices_size());
  for (int i = 0; i < p.vertices_size(); ++i) {
    const proto::Point2& v = p.vertices(i);
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) {
      throw field_error(file, field + ".vertices[" + std::to_string(i) + "]", "not a finite number");
    }
    out.col(i) << v.x(), v.y();
  }
  if (!geo::is_simple_polygon(out)) {
    throw field_error(file, field, "edges cross or repeat a vertex (not a simple polygon)");
  }
  if (std::abs(geo::signed_area(out)) <= 0.0) throw field_error(file, field, "has zero area");
  return out;
}

std::string stem_of(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  for (const char* suffix : kWorkspaceSuffixes) {
    if (ends_with(name, suffix)) return name.substr(0, name.size() - std::string(suffix).size());
  }
  if (ends_with(name, ".txtpb")) return name.substr(0, name.size() - 6);
  return fs::path(path).stem().string();
}

Workspace load_polygon_file(const std::string& path, const WorkspaceLoadConfig& config) {
  std::ifstream in(path);
  if (!in) throw WorkspaceError(path + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  proto::Workspace message;
  google::protobuf::TextFormat::Parser parser;
  CollectErrors errors(text);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &message)) {
    throw WorkspaceError(path + ":" + (errors.first().empty() ? std::string(" not a situated.proto.Workspace text") : errors.first()));
  }
  return workspace_from_proto(message, path, config);
}

Workspace load_map_file(const std::string& path, const WorkspaceLoadConfig& config) {
  geo::OccupancyGrid grid = load_map_server_yaml(path);
  Workspace ws{stem_of(path), "", geo::World::from_grid(std::move(grid), config.grid), std::nullopt, path};
  return ws;
}

}  // namespace

WorkspaceLoadConfig workspace_load_config_defaults() {
  WorkspaceLoadConfig c;
  c.start_clearance_m = 0.2;
  c.grid = geo::grid_world_config_defaults();
  return c;
}

Workspace workspace_from_proto(const proto::Workspace& message, const std::string& source,
                               const WorkspaceLoadConfig& config) {
  if (!message.has_boundary()) throw field_error(source, "boundary", "missing");
  const geo::Polygon boundary = to_polygon(message.boundary(), source, "boundary");
  std::vector<geo::Polygon> obstacles;
  for (int i = 0; i < message.obstacles_size(); ++i) {
    const std::string field = "obstacles[" + std::to_string(i) + "]";
    geo::Polygon o = to_polygon(message.obstacles(i), source, field);
    // Every obstacle vertex inside or on the boundary.
    for (Eigen::Index k = 0; k < o.cols(); ++k) {
      const geo::Vec2 v = o.col(k);
      if (!geo::point_in_polygon(boundary, v) &&
          geo::point_polygon_boundary_distance(boundary, v) > kOnBoundaryTolerance) {
        throw field_error(source, field + ".vertices[" + std::to_string(k) + "]",
                          "(" + fmt_m(v.x()) + ", " + fmt_m(v.y()) + ") lies outside the boundary");
      }
    }
    obstacles.push_back(std::move(o));
  }
  if (!message.has_start()) throw field_error(source, "start", "missing (a polygon workspace needs a start pose)");
  const proto::Pose2& s = message.start();
  if (!std::isfinite(s.x()) || !std::isfinite(s.y()) || !std::isfinite(s.theta())) {
    throw field_error(source, "start", "not a finite number");
  }
  geo::World world(geo::PolygonWorld(boundary, std::move(obstacles)));
  const geo::Vec2 p(s.x(), s.y());
  const std::string where = "start pose (" + fmt_m(s.x()) + ", " + fmt_m(s.y()) + ")";
  if (world.is_solid(p)) throw field_error(source, "start", where + " is inside a wall or outside the boundary");
  const double clearance = world.clearance(p, config.start_clearance_m);
  if (clearance < config.start_clearance_m) {
    throw field_error(source, "start", where + " is only " + fmt_m(clearance) +
                                           " m from a wall; the robot needs " + fmt_m(config.start_clearance_m) + " m");
  }
  std::string name = message.name().empty() ? stem_of(source) : message.name();
  return Workspace{std::move(name), message.description(), std::move(world),
                   geo::Pose2{s.x(), s.y(), s.theta()}, source};
}

Workspace load_workspace(const std::string& path, const WorkspaceLoadConfig& config) {
  if (ends_with(path, ".yaml") || ends_with(path, ".yml")) return load_map_file(path, config);
  if (ends_with(path, ".txtpb")) return load_polygon_file(path, config);
  throw WorkspaceError(path + ": unknown workspace type (expected .yaml/.yml map_server map or .txtpb polygon workspace)");
}

fs::path resolve_workspace(const std::string& name_or_path, const std::vector<fs::path>& search_dirs) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return fs::path(name_or_path);
  std::vector<std::string> tried{name_or_path};
  const bool looks_like_path = name_or_path.find('/') != std::string::npos;
  if (!looks_like_path && !name_or_path.empty()) {
    for (const fs::path& dir : search_dirs) {
      for (const char* suffix : kWorkspaceSuffixes) {
        const fs::path candidate = dir / (name_or_path + suffix);
        if (fs::is_regular_file(candidate, ec)) return candidate;
        tried.push_back(candidate.string());
      }
    }
  }
  std::string msg = "workspace '" + name_or_path + "' not found; tried:";
  for (const std::string& t : tried) msg += " " + t;
  const std::vector<std::string> names = list_workspaces(search_dirs);
  if (!names.empty()) {
    msg += "; available:";
    for (const std::string& n : names) msg += " " + n;
  }
  throw WorkspaceError(msg);
}

std::vector<fs::path> default_search_dirs() {
  std::vector<fs::path> dirs;
  auto add = [&dirs](const fs::path& d) {
    if (!d.empty() && std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
  };
  if (const char* env = std::getenv("SITUATED_WORKSPACE_PATH")) {
    std::stringstream list(env);
    std::string dir;
    while (std::getline(list, dir, ':')) add(dir);
  }
  add(fs::path("deploy") / "workspaces");
  add(fs::path(SITUATED_WORKSPACE_SOURCE_DIR));
  return dirs;
}

std::vector<std::string> list_workspaces(const std::vector<fs::path>& search_dirs) {
  std::set<std::string> names;
  for (const fs::path& dir : search_dirs) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      const std::string file = it->path().filename().string();
      for (const char* suffix : kWorkspaceSuffixes) {
        if (ends_with(file, suffix)) {
          names.insert(file.substr(0, file.size() - std::string(suffix).size()));
          break;
        }
      }
    }
  }
  return {names.begin(), names.end()};
}

nlohmann::json occupancy_json(const Workspace& workspace, double resolution_for_polygons) {
  auto to_json = [](const geo::OccupancyGrid& g) {
    nlohmann::json j;
    j["width"] = g.width;
    j["height"] = g.height;
    j["resolution"] = g.resolution;
    j["origin"] = {g.origin.x, g.origin.y, g.origin.theta};
    std::vector<int> data(g.data.begin(), g.data.end());
    j["data"] = std::move(data);
    return j;
  };
  if (const geo::GridWorld* grid = workspace.world.grid()) return to_json(grid->grid());
  if (!(resolution_for_polygons > 0.0) || !std::isfinite(resolution_for_polygons)) {
    throw WorkspaceError(workspace.source_path + ": occupancy_json: resolution must be positive");
  }
  const geo::PolygonWorld& polygons = *workspace.world.polygons();
  return to_json(geo::rasterize(polygons, resolution_for_polygons,
                                kPolygonMapMarginCells * resolution_for_polygons));
}

}  // namespace situated::workspace
