#include "layout.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace situated::mapgen::detail {

void fill(geometry::OccupancyGrid& grid, const CellRect& r, std::int8_t v) {
  for (int y = std::max(r.y0, 0); y < std::min(r.y1, grid.height); ++y)
    for (int x = std::max(r.x0, 0); x < std::min(r.x1, grid.width); ++x) grid.at(x, y) = v;
}

bool all_are(const geometry::OccupancyGrid& grid, const CellRect& r, std::int8_t v) {
  if (r.x0 < 0 || r.y0 < 0 || r.x1 > grid.width || r.y1 > grid.height) return false;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (grid.at(x, y) != v) return false;
  return true;
}

int to_cells(double m, double resolution) { return std::max(1, static_cast<int>(std::lround(m / resolution))); }

int draw_cells(Rng& rng, double lo_m, double hi_m, double resolution) {
  // Whole cells within [lo, hi], rounding lo up so that no draw falls below it.
  const int lo = std::max(1, static_cast<int>(std::ceil(lo_m / resolution - 1e-9)));
  const int hi = static_cast<int>(std::floor(hi_m / resolution + 1e-9));
  return draw_int(rng, lo, hi);
}

int draw_int(Rng& rng, int lo, int hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<int>(rng.below(static_cast<uint64_t>(hi - lo + 1)));
}

Axis draw_axis(Rng& rng, int blocks, const MapgenConfig& cfg) {
  const double res = cfg.resolution_m;
  Axis a;
  int pos = to_cells(cfg.border_m, res);
  for (int k = 0; k <= blocks; ++k) {
    a.line_start.push_back(pos);
    a.line_width.push_back(draw_cells(rng, cfg.corridor_min_m, cfg.corridor_max_m, res));
    pos += a.line_width.back();
    if (k == blocks) break;
    a.block_start.push_back(pos);
    a.block_size.push_back(draw_cells(rng, cfg.block_min_m, cfg.block_max_m, res));
    pos += a.block_size.back();
  }
  a.total = pos + to_cells(cfg.border_m, res);
  return a;
}

CellRect Layout::node(int i, int j) const {
  const auto ui = static_cast<size_t>(i), uj = static_cast<size_t>(j);
  return {x.line_start[ui], y.line_start[uj], x.line_start[ui] + x.line_width[ui], y.line_start[uj] + y.line_width[uj]};
}

CellRect Layout::block(int i, int j) const {
  const auto ui = static_cast<size_t>(i), uj = static_cast<size_t>(j);
  return {x.block_start[ui], y.block_start[uj], x.block_start[ui] + x.block_size[ui], y.block_start[uj] + y.block_size[uj]};
}

CellRect Layout::segment(const Segment& s) const {
  const auto ui = static_cast<size_t>(s.i), uj = static_cast<size_t>(s.j);
  if (s.along_x)
    return {x.block_start[ui], y.line_start[uj], x.block_start[ui] + x.block_size[ui], y.line_start[uj] + y.line_width[uj]};
  return {x.line_start[ui], y.block_start[uj], x.line_start[ui] + x.line_width[ui], y.block_start[uj] + y.block_size[uj]};
}

bool Layout::has(bool along_x, int i, int j) const {
  return std::any_of(kept.begin(), kept.end(), [&](const Segment& s) { return s.along_x == along_x && s.i == i && s.j == j; });
}

namespace {

// Union-find over the lattice nodes, with path halving.
struct Forest {
  std::vector<int> parent;
  explicit Forest(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int root(int a) {
    while (parent[static_cast<size_t>(a)] != a) a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  }
  bool join(int a, int b) {
    a = root(a);
    b = root(b);
    if (a == b) return false;
    parent[static_cast<size_t>(a)] = b;
    return true;
  }
};

std::vector<Segment> all_segments(int nx, int ny) {
  std::vector<Segment> s;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) s.push_back({true, i, j});
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i < nx; ++i) s.push_back({false, i, j});
  return s;
}

// Fisher-Yates with the map's generator (std::shuffle's result is implementation-defined).
void shuffle(std::vector<Segment>& v, Rng& rng) {
  for (size_t k = v.size(); k > 1; --k) std::swap(v[k - 1], v[rng.below(k)]);
}

void count_degrees(Layout& l) {
  const int nx = l.nodes_x();
  l.degree.assign(static_cast<size_t>(nx * l.nodes_y()), 0);
  std::vector<std::uint8_t> along_x(l.degree.size(), 0), along_y(l.degree.size(), 0);
  for (const Segment& s : l.kept) {
    const size_t a = static_cast<size_t>(s.j * nx + s.i);
    const size_t b = s.along_x ? a + 1 : a + static_cast<size_t>(nx);
    ++l.degree[a];
    ++l.degree[b];
    auto& mark = s.along_x ? along_x : along_y;
    mark[a] = mark[b] = 1;
  }
  l.turns.resize(l.degree.size());
  for (size_t k = 0; k < l.degree.size(); ++k) l.turns[k] = along_x[k] && along_y[k] ? 1 : 0;
}

}  // namespace

Layout draw_layout(Rng& rng, const MapgenConfig& cfg) {
  Layout l;
  l.x = draw_axis(rng, cfg.blocks_x, cfg);
  l.y = draw_axis(rng, cfg.blocks_y, cfg);
  const int nx = l.nodes_x();
  std::vector<Segment> segments = all_segments(nx, l.nodes_y());
  shuffle(segments, rng);
  // Random Kruskal: a segment joining two trees is kept; one closing a loop with loop_probability.
  Forest forest(nx * l.nodes_y());
  for (const Segment& s : segments) {
    const int a = s.j * nx + s.i;
    const int b = s.along_x ? a + 1 : a + nx;
    const bool tree = forest.join(a, b);
    if (rng.bernoulli(cfg.loop_probability) || tree) l.kept.push_back(s);
  }
  count_degrees(l);
  return l;
}

}  // namespace situated::mapgen::detail
