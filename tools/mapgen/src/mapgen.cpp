#include "situated/mapgen/mapgen.hpp"

#include <algorithm>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "layout.hpp"
#include "situated/core/random.hpp"
#include "situated/mapgen/free_space.hpp"

namespace situated::mapgen {
namespace {

using detail::CellRect;
using detail::Layout;
using detail::Segment;
using geometry::kCellFree;
using geometry::kCellOccupied;

// A unit step along a grid axis.
struct Dir {
  int dx = 0, dy = 0;
};
constexpr Dir kDirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};

// The box of cells at depth a0..a1 (away from a wall in direction d, from the free cell `face`
// next to it) and lateral offset l0..l1 (lateral axis = d turned by +90 degrees).
CellRect frame_rect(geometry::CellIndex face, Dir d, int a0, int a1, int l0, int l1) {
  auto at = [&](int a, int l) { return geometry::CellIndex{face.x - d.dx * a - d.dy * l, face.y - d.dy * a + d.dx * l}; };
  const geometry::CellIndex p = at(a0, l0), q = at(a1 - 1, l1 - 1);
  return {std::min(p.x, q.x), std::min(p.y, q.y), std::max(p.x, q.x) + 1, std::max(p.y, q.y) + 1};
}

// The spur box off a segment on one side (high: +y or +x), and the box around it that must be solid.
std::pair<CellRect, CellRect> spur_boxes(const CellRect& seg, bool along_x, bool high, int pos, int width, int depth, int margin) {
  if (along_x) {
    const int y0 = high ? seg.y1 : seg.y0 - depth;
    const CellRect spur{pos, y0, pos + width, y0 + depth};
    const CellRect around{pos - margin, high ? y0 : y0 - margin, pos + width + margin, high ? y0 + depth + margin : y0 + depth};
    return {spur, around};
  }
  const int x0 = high ? seg.x1 : seg.x0 - depth;
  const CellRect spur{x0, pos, x0 + depth, pos + width};
  const CellRect around{high ? x0 : x0 - margin, pos - margin, high ? x0 + depth + margin : x0 + depth, pos + width + margin};
  return {spur, around};
}

class Builder {
 public:
  Builder(const MapgenConfig& cfg, Rng& rng) : cfg_(cfg), rng_(rng), gap_(detail::to_cells(cfg.min_width_m, cfg.resolution_m)) {}

  std::optional<GeneratedMap> build() {
    layout_ = detail::draw_layout(rng_, cfg_);
    map_.grid = geometry::make_grid(layout_.x.total, layout_.y.total, cfg_.resolution_m, kCellOccupied);
    carve_streets();
    for (int j = 0; j + 1 < layout_.nodes_y(); ++j)
      for (int i = 0; i + 1 < layout_.nodes_x(); ++i) add_room(i, j);
    repeat(cfg_.spurs, [this] { return add_spur(); }, map_.stats.spurs);
    repeat(cfg_.pillars, [this] { return add_pillar(); }, map_.stats.pillars);
    repeat(cfg_.stubs, [this] { return add_stub(); }, map_.stats.stubs);
    const std::optional<geometry::Pose2> start = start_pose();
    if (!start) return std::nullopt;
    map_.start = *start;
    return std::move(map_);
  }

 private:
  double res() const { return cfg_.resolution_m; }
  int cells(double lo_m, double hi_m) { return detail::draw_cells(rng_, lo_m, hi_m, res()); }

  // Tries `count` features, each up to placement_tries times; counts those placed.
  template <typename F>
  void repeat(int count, F&& place, int& placed) {
    for (int n = 0; n < count; ++n)
      for (int t = 0; t < cfg_.placement_tries; ++t)
        if (place()) {
          ++placed;
          break;
        }
  }

  void carve_streets() {
    for (const Segment& s : layout_.kept) detail::fill(map_.grid, layout_.segment(s), kCellFree);
    for (int j = 0; j < layout_.nodes_y(); ++j)
      for (int i = 0; i < layout_.nodes_x(); ++i) count_node(i, j);
  }

  void count_node(int i, int j) {
    const size_t k = static_cast<size_t>(j * layout_.nodes_x() + i);
    const int degree = layout_.degree[k];
    if (degree == 0) return;
    detail::fill(map_.grid, layout_.node(i, j), kCellFree);
    MapStats& s = map_.stats;
    if (degree == 4) ++s.crossings;
    else if (degree == 3) ++s.t_junctions;
    else if (degree == 2) ++(layout_.turns[k] ? s.l_corners : s.straights);
    else ++s.street_ends;
  }

  // The block's sides that border a kept street: 0 south, 1 north, 2 west, 3 east.
  std::vector<int> street_sides(int i, int j) const {
    std::vector<int> sides;
    if (layout_.has(true, i, j)) sides.push_back(0);
    if (layout_.has(true, i, j + 1)) sides.push_back(1);
    if (layout_.has(false, i, j)) sides.push_back(2);
    if (layout_.has(false, i + 1, j)) sides.push_back(3);
    return sides;
  }

  void add_room(int i, int j) {
    if (!rng_.bernoulli(cfg_.room_probability)) return;
    std::vector<int> sides = street_sides(i, j);
    const CellRect block = layout_.block(i, j);
    const int wall = cells(cfg_.room_wall_min_m, cfg_.room_wall_max_m);
    const CellRect inside{block.x0 + wall, block.y0 + wall, block.x1 - wall, block.y1 - wall};
    // Room for a door with a piece of wall on each side of it.
    const int least = std::max(gap_, detail::to_cells(cfg_.door_min_m, res())) + 2 * wall;
    if (sides.empty() || inside.width() < least || inside.height() < least) return;
    detail::fill(map_.grid, inside, kCellFree);
    ++map_.stats.rooms;
    const int doors = 1 + (sides.size() > 1 && rng_.bernoulli(cfg_.second_door_probability) ? 1 : 0);
    for (int d = 0; d < doors; ++d) {
      const size_t pick = rng_.below(sides.size());
      add_door(block, inside, wall, sides[pick]);
      sides.erase(sides.begin() + static_cast<std::ptrdiff_t>(pick));
    }
  }

  // A door through the wall on one side, at least `wall` cells from the room's corners.
  void add_door(const CellRect& block, const CellRect& inside, int wall, int side) {
    const bool along_x = side < 2;  // the door runs along x in the south and north walls
    const int lo = (along_x ? inside.x0 : inside.y0) + wall, hi = (along_x ? inside.x1 : inside.y1) - wall;
    const int width = std::min(cells(cfg_.door_min_m, cfg_.door_max_m), hi - lo);
    const int pos = detail::draw_int(rng_, lo, hi - width);
    CellRect door;
    switch (side) {
      case 0: door = {pos, block.y0, pos + width, inside.y0}; break;
      case 1: door = {pos, inside.y1, pos + width, block.y1}; break;
      case 2: door = {block.x0, pos, inside.x0, pos + width}; break;
      default: door = {inside.x1, pos, block.x1, pos + width}; break;
    }
    detail::fill(map_.grid, door, kCellFree);
    ++map_.stats.doors;
  }

  // A dead-end corridor into solid space beside a street, solid spur_margin_m all round.
  bool add_spur() {
    if (layout_.kept.empty()) return false;
    const Segment& s = layout_.kept[rng_.below(layout_.kept.size())];
    const CellRect seg = layout_.segment(s);
    const bool high = rng_.bernoulli(0.5);
    const int width = cells(cfg_.spur_width_min_m, cfg_.spur_width_max_m);
    const int depth = cells(cfg_.spur_depth_min_m, cfg_.spur_depth_max_m);
    const int length = s.along_x ? seg.width() : seg.height();
    if (length < width) return false;
    const int pos = detail::draw_int(rng_, s.along_x ? seg.x0 : seg.y0, (s.along_x ? seg.x1 : seg.y1) - width);
    const int margin = detail::to_cells(cfg_.spur_margin_m, res());
    const auto [spur, around] = spur_boxes(seg, s.along_x, high, pos, width, depth, margin);
    if (!detail::all_are(map_.grid, around, kCellOccupied)) return false;
    detail::fill(map_.grid, spur, kCellFree);
    return true;
  }

  // A square or round pillar with min_width_m of free space on every side.
  bool add_pillar() {
    const int side = cells(cfg_.pillar_min_m, cfg_.pillar_max_m);
    const int x0 = detail::draw_int(rng_, 0, map_.grid.width - side), y0 = detail::draw_int(rng_, 0, map_.grid.height - side);
    const bool round = rng_.bernoulli(0.5);
    const CellRect box{x0, y0, x0 + side, y0 + side};
    if (!detail::all_are(map_.grid, {x0 - gap_, y0 - gap_, x0 + side + gap_, y0 + side + gap_}, kCellFree)) return false;
    if (!round) {
      detail::fill(map_.grid, box, kCellOccupied);
      return true;
    }
    // Round: the cells whose centres lie within the inscribed circle (in cells, from the box centre).
    const double r = 0.5 * side;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x) {
        const double dx = x + 0.5 - (x0 + r), dy = y + 0.5 - (y0 + r);
        if (dx * dx + dy * dy <= r * r) map_.grid.at(x, y) = kCellOccupied;
      }
    return true;
  }

  // A thin stub standing out of a straight stretch of wall, min_width_m free beside and beyond it.
  bool add_stub() {
    geometry::CellIndex face{detail::draw_int(rng_, 0, map_.grid.width - 1), detail::draw_int(rng_, 0, map_.grid.height - 1)};
    const Dir d = kDirs[rng_.below(4)];
    if (map_.grid.at(face.x, face.y) != kCellFree) return false;
    // Walk to the wall: face is the last free cell before it.
    while (map_.grid.in_bounds(face.x + d.dx, face.y + d.dy) && map_.grid.at(face.x + d.dx, face.y + d.dy) == kCellFree) {
      face.x += d.dx;
      face.y += d.dy;
    }
    const int length = cells(cfg_.stub_min_m, cfg_.stub_max_m);
    const int thick = detail::to_cells(cfg_.stub_thickness_m, res());
    if (!detail::all_are(map_.grid, frame_rect(face, d, -1, 0, -gap_, thick + gap_), kCellOccupied)) return false;
    if (!detail::all_are(map_.grid, frame_rect(face, d, 0, length + gap_, -gap_, thick + gap_), kCellFree)) return false;
    detail::fill(map_.grid, frame_rect(face, d, 0, length, 0, thick), kCellOccupied);
    return true;
  }

  // The middle of a street segment, heading along it, with free space half min_width_m around.
  std::optional<geometry::Pose2> start_pose() {
    const size_t n = layout_.kept.size();
    const size_t first = n > 0 ? rng_.below(n) : 0;
    const int half = gap_ / 2 - 1;
    for (size_t k = 0; k < n; ++k) {
      const Segment& s = layout_.kept[(first + k) % n];
      const CellRect seg = layout_.segment(s);
      const int cx = (seg.x0 + seg.x1) / 2, cy = (seg.y0 + seg.y1) / 2;
      if (!detail::all_are(map_.grid, {cx - half, cy - half, cx + half, cy + half}, kCellFree)) continue;
      // Heading along the segment, either way.
      const double along = s.along_x ? 0.0 : 0.5 * std::numbers::pi;
      const double theta = rng_.bernoulli(0.5) ? along : along - std::numbers::pi;
      return geometry::Pose2{cx * res(), cy * res(), theta};
    }
    return std::nullopt;
  }

  const MapgenConfig& cfg_;
  Rng& rng_;
  int gap_;  // cells, min_width_m
  Layout layout_;
  GeneratedMap map_;
};

}  // namespace

GeneratedMap generate_map(const MapgenConfig& cfg, uint64_t seed) {
  validate(cfg);
  Rng rng(seed);
  for (int attempt = 1; attempt <= cfg.max_attempts; ++attempt) {
    std::optional<GeneratedMap> map = Builder(cfg, rng).build();
    if (!map || !check_free_space(map->grid, cfg.min_width_m).ok()) continue;
    map->seed = seed;
    map->attempts = attempt;
    return std::move(*map);
  }
  throw std::runtime_error("mapgen: seed " + std::to_string(seed) + ": no map passed the free-space check in " +
                           std::to_string(cfg.max_attempts) + " attempts (max_attempts)");
}

}  // namespace situated::mapgen
