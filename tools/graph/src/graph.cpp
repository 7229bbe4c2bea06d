#include "situated/graph/graph.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace situated::graph {

namespace {
constexpr double kTie = 1e-9;  // m, distances closer than this are equal

double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi)); }
}  // namespace

const char* to_string(NodeKind kind) { return kind == NodeKind::Terminal ? "terminal" : "branch"; }

void Graph::index() {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id != static_cast<int>(i))
      throw std::runtime_error("graph: nodes[" + std::to_string(i) + "].id is " + std::to_string(nodes[i].id));
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.from < b.from || (a.from == b.from && a.decision < b.decision); });
  edge_of_.assign(2 * nodes.size(), -1);
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    if (e.from < 0 || e.from >= size() || e.to < 0 || e.to >= size() || e.decision < 0 || e.decision > 1)
      throw std::runtime_error("graph: edge " + std::to_string(i) + " (" + std::to_string(e.from) + ", " +
                               std::to_string(e.decision) + ") -> " + std::to_string(e.to) + " is out of range");
    if (!is_branch(e.from) && e.decision != 0)
      throw std::runtime_error("graph: terminal node " + std::to_string(e.from) + " has an edge with decision 1");
    int& slot = edge_of_[2 * static_cast<size_t>(e.from) + static_cast<size_t>(e.decision)];
    if (slot >= 0)
      throw std::runtime_error("graph: two edges for (" + std::to_string(e.from) + ", " + std::to_string(e.decision) + ")");
    slot = static_cast<int>(i);
  }
}

const Edge* Graph::edge(int node, int decision) const {
  if (node < 0 || node >= size() || edge_of_.size() != 2 * nodes.size()) return nullptr;
  const int d = is_branch(node) ? (decision != 0 ? 1 : 0) : 0;
  const int i = edge_of_[2 * static_cast<size_t>(node) + static_cast<size_t>(d)];
  return i < 0 ? nullptr : &edges[static_cast<size_t>(i)];
}

std::optional<int> Graph::next(int node, int decision) const {
  const Edge* e = edge(node, decision);
  return e ? std::optional<int>(e->to) : std::nullopt;
}

std::optional<int> Graph::locate(const Pose& pose, std::optional<NodeKind> kind) const {
  std::optional<int> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Node& n : nodes) {
    if (kind && n.kind != *kind) continue;
    const double d = std::hypot(pose.x - n.x, pose.y - n.y);
    const double h = angle_diff(pose.yaw, n.heading);
    if (d > locate_config.radius || h > locate_config.heading) continue;
    const double cost = (d / locate_config.radius) * (d / locate_config.radius) +
                        (h / locate_config.heading) * (h / locate_config.heading);
    if (cost < best_d) {
      best_d = cost;
      best = n.id;
    }
  }
  return best;
}

std::vector<int> run_program(const Graph& g, int from, std::span<const uint8_t> program) {
  std::vector<int> visited{from};
  int at = from;
  for (uint8_t x : program) {
    const std::optional<int> nx = g.next(at, x);
    if (!nx) break;
    at = *nx;
    visited.push_back(at);
  }
  return visited;
}

TravelledRoute travelled_route(const Graph& g, std::span<const int> nodes, std::span<const uint8_t> decisions,
                               std::span<const double> measured) {
  if (nodes.empty() || decisions.size() + 1 != nodes.size() || measured.size() != decisions.size())
    throw std::invalid_argument("travelled_route: " + std::to_string(nodes.size()) + " nodes need one fewer decisions and distances, got " +
                                std::to_string(decisions.size()) + " and " + std::to_string(measured.size()));
  TravelledRoute r;
  for (size_t k = 0; k < decisions.size(); ++k) {
    const bool known = nodes[k] >= 0 && nodes[k] < g.size() && nodes[k + 1] >= 0;
    const Edge* e = known ? g.edge(nodes[k], decisions[k]) : nullptr;
    if (e != nullptr && e->to == nodes[k + 1]) {
      r.distance += e->distance;
    } else {
      r.distance += measured[k];
      ++r.off_graph;
    }
    ++r.steps;
  }
  return r;
}

namespace {
// Best ways of reaching every node in exactly k steps, k = 0..max_steps.
struct Cell {
  bool reached = false;
  double distance = 0.0;
  std::vector<uint8_t> program;
};
using Layers = std::vector<std::vector<Cell>>;

bool better(double d, const std::vector<uint8_t>& p, const Cell& c) {
  if (!c.reached) return true;
  if (d < c.distance - kTie) return true;
  if (d > c.distance + kTie) return false;
  return p < c.program;
}

Layers layers_from(const Graph& g, int from, int max_steps) {
  const size_t n = g.nodes.size();
  Layers layers(1, std::vector<Cell>(n));
  layers[0][static_cast<size_t>(from)] = {true, 0.0, {}};
  for (int k = 1; k <= max_steps; ++k) {
    std::vector<Cell> next(n);
    bool any = false;
    const std::vector<Cell>& prev = layers.back();
    for (size_t u = 0; u < n; ++u) {
      if (!prev[u].reached) continue;
      const int decisions = g.is_branch(static_cast<int>(u)) ? 2 : 1;
      for (int d = 0; d < decisions; ++d) {
        const Edge* e = g.edge(static_cast<int>(u), d);
        if (!e) continue;
        std::vector<uint8_t> p = prev[u].program;
        p.push_back(static_cast<uint8_t>(d));
        const double dist = prev[u].distance + e->distance;
        Cell& c = next[static_cast<size_t>(e->to)];
        if (better(dist, p, c)) c = {true, dist, std::move(p)};
        any = true;
      }
    }
    if (!any) break;
    layers.push_back(std::move(next));
  }
  return layers;
}

std::optional<Route> pick(const Graph& g, const Layers& layers, int from, int to, RouteMetric metric) {
  if (from == to) return Route{{}, {}, {from}, 0.0};
  const Cell* best = nullptr;
  for (size_t k = 1; k < layers.size(); ++k) {
    const Cell& c = layers[k][static_cast<size_t>(to)];
    if (!c.reached) continue;
    if (metric == RouteMetric::Steps) {
      best = &c;  // the first layer reaching it; within a layer, the least distance
      break;
    }
    if (!best || c.distance < best->distance - kTie) best = &c;  // fewer steps win ties
  }
  if (!best) return std::nullopt;
  Route r;
  r.program = best->program;
  r.distance = best->distance;
  r.nodes = run_program(g, from, r.program);
  for (size_t i = 0; i < r.program.size(); ++i) {
    if (g.is_branch(r.nodes[i])) r.branch_plan.push_back(r.program[i]);
    r.reliability *= g.edge(r.nodes[i], r.program[i])->agreement;
  }
  return r;
}

void check_node(const Graph& g, int node, const char* what) {
  if (node < 0 || node >= g.size())
    throw std::out_of_range(std::string("graph: ") + what + " node " + std::to_string(node) + " is not in the graph (" +
                            std::to_string(g.size()) + " nodes)");
}
}  // namespace

std::optional<Route> shortest_route(const Graph& g, int from, int to, RouteMetric metric, int max_steps) {
  check_node(g, from, "from");
  check_node(g, to, "to");
  // With positive distances no shortest route repeats a node: size() steps are enough.
  const int k = max_steps < 0 ? g.size() : max_steps;
  return pick(g, layers_from(g, from, k), from, to, metric);
}

Reachability reachability(const Graph& g, int tau_max) {
  Reachability r;
  r.tau_max = tau_max;
  const size_t n = g.nodes.size();
  r.min_steps.assign(n, std::vector<int>(n, -1));
  r.distance.assign(n, std::vector<double>(n, -1.0));
  for (size_t a = 0; a < n; ++a) {
    // Breadth first for the fewest steps.
    std::deque<int> queue{static_cast<int>(a)};
    r.min_steps[a][a] = 0;
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      for (int d = 0; d < (g.is_branch(u) ? 2 : 1); ++d) {
        const Edge* e = g.edge(u, d);
        if (!e || r.min_steps[a][static_cast<size_t>(e->to)] >= 0) continue;
        r.min_steps[a][static_cast<size_t>(e->to)] = r.min_steps[a][static_cast<size_t>(u)] + 1;
        queue.push_back(e->to);
      }
    }
    const Layers layers = layers_from(g, static_cast<int>(a), tau_max);
    for (size_t b = 0; b < n; ++b) {
      const std::optional<Route> route = pick(g, layers, static_cast<int>(a), static_cast<int>(b), RouteMetric::Distance);
      if (route) r.distance[a][b] = route->distance;
      if (a != b && r.min_steps[a][b] >= 0 && r.min_steps[a][b] <= tau_max) ++r.pairs_within;
    }
  }
  return r;
}

std::string program_string(std::span<const uint8_t> program) {
  std::string s;
  for (uint8_t x : program) s.push_back(x ? '1' : '0');
  return s;
}

nlohmann::json to_json(const Graph& g) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const Node& n : g.nodes)
    nodes.push_back({{"id", n.id},
                     {"kind", to_string(n.kind)},
                     {"x", n.x},
                     {"y", n.y},
                     {"heading", n.heading},
                     {"visits", n.visits},
                     {"place", n.place},
                     {"spread", n.spread},
                     {"heading_spread", n.heading_spread}});
  nlohmann::json edges = nlohmann::json::array();
  for (const Edge& e : g.edges) {
    nlohmann::json outcomes = nlohmann::json::array();
    for (const Edge::Outcome& o : e.outcomes) outcomes.push_back({{"to", o.to}, {"count", o.count}});
    nlohmann::json path = nlohmann::json::array();
    for (const Point& p : e.path) path.push_back({std::round(p.x * 1000.0) / 1000.0, std::round(p.y * 1000.0) / 1000.0});
    edges.push_back({{"from", e.from},
                     {"decision", e.decision},
                     {"to", e.to},
                     {"distance", e.distance},
                     {"agreement", e.agreement},
                     {"trials", e.trials},
                     {"outcomes", outcomes},
                     {"path", path}});
  }
  return {{"workspace", g.workspace},
          {"nodes", nodes},
          {"edges", edges},
          {"locate", {{"radius_m", g.locate_config.radius}, {"heading_rad", g.locate_config.heading}}}};
}

namespace {
template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error("graph.json: " + where + "." + key + " is missing");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error("graph.json: " + where + "." + key + " has the wrong type");
  }
}
}  // namespace

Graph graph_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("graph.json: not a JSON object");
  Graph g;
  g.workspace = field<std::string>(j, "workspace", "graph");
  if (j.contains("locate")) {
    g.locate_config.radius = field<double>(j["locate"], "radius_m", "locate");
    g.locate_config.heading = field<double>(j["locate"], "heading_rad", "locate");
  }
  const auto nodes = field<nlohmann::json>(j, "nodes", "graph");
  const auto edges = field<nlohmann::json>(j, "edges", "graph");
  if (!nodes.is_array()) throw std::runtime_error("graph.json: nodes is not an array");
  if (!edges.is_array()) throw std::runtime_error("graph.json: edges is not an array");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = "nodes[" + std::to_string(i) + "]";
    Node n;
    n.id = field<int>(nodes[i], "id", where);
    const std::string kind = field<std::string>(nodes[i], "kind", where);
    if (kind != "branch" && kind != "terminal")
      throw std::runtime_error("graph.json: " + where + ".kind is '" + kind + "', expected branch or terminal");
    n.kind = kind == "terminal" ? NodeKind::Terminal : NodeKind::Branch;
    n.x = field<double>(nodes[i], "x", where);
    n.y = field<double>(nodes[i], "y", where);
    n.heading = field<double>(nodes[i], "heading", where);
    n.visits = nodes[i].value("visits", 0);
    n.place = nodes[i].value("place", n.id);
    n.spread = nodes[i].value("spread", 0.0);
    n.heading_spread = nodes[i].value("heading_spread", 0.0);
    g.nodes.push_back(n);
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    const std::string where = "edges[" + std::to_string(i) + "]";
    Edge e;
    e.from = field<int>(edges[i], "from", where);
    e.decision = field<int>(edges[i], "decision", where);
    e.to = field<int>(edges[i], "to", where);
    e.distance = field<double>(edges[i], "distance", where);
    e.agreement = edges[i].value("agreement", 1.0);
    e.trials = edges[i].value("trials", 0);
    if (edges[i].contains("outcomes") && edges[i]["outcomes"].is_array())
      for (const auto& o : edges[i]["outcomes"])
        if (o.is_object()) e.outcomes.push_back({o.value("to", -1), o.value("count", 0)});
    if (edges[i].contains("path") && edges[i]["path"].is_array())
      for (const auto& p : edges[i]["path"])
        if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
          e.path.push_back({p[0].get<double>(), p[1].get<double>()});
    g.edges.push_back(std::move(e));
  }
  try {
    g.index();
  } catch (const std::runtime_error& err) {
    std::string what = err.what();
    if (what.rfind("graph: ", 0) == 0) what.erase(0, 7);
    throw std::runtime_error("graph.json: " + what);
  }
  return g;
}

nlohmann::json routes_json(const Graph& g, int tau_max) {
  nlohmann::json out = nlohmann::json::array();
  const Reachability reach = reachability(g, tau_max);
  for (int a = 0; a < g.size(); ++a) {
    const Layers layers = layers_from(g, a, tau_max);
    for (int b = 0; b < g.size(); ++b) {
      if (a == b) continue;
      const std::optional<Route> r = pick(g, layers, a, b, RouteMetric::Distance);
      if (!r) continue;
      out.push_back({{"from", a},
                     {"to", b},
                     {"steps", r->steps()},
                     {"distance", r->distance},
                     {"reliability", r->reliability},
                     {"program", program_string(r->program)},
                     {"branch_plan", program_string(r->branch_plan)},
                     {"min_steps", reach.min_steps[static_cast<size_t>(a)][static_cast<size_t>(b)]}});
    }
  }
  return out;
}

}  // namespace situated::graph
