// The ground-truth graph (tools/graph): routes on hand-made graphs, graph.json, and the probe of
// the noise-free simulator on t-maze and paper-room.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "situated/core/random.hpp"
#include "situated/graph/graph.hpp"
#include "situated/graph/probe.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::graph {
namespace {

namespace fs = std::filesystem;

Graph make_graph(std::vector<NodeKind> kinds, std::vector<std::tuple<int, int, int, double>> edges) {
  Graph g;
  g.workspace = "test";
  for (size_t i = 0; i < kinds.size(); ++i) {
    Node n;
    n.id = static_cast<int>(i);
    n.kind = kinds[i];
    n.x = static_cast<double>(i);
    n.place = n.id;
    g.nodes.push_back(n);
  }
  for (const auto& [from, d, to, dist] : edges) {
    Edge e;
    e.from = from;
    e.decision = d;
    e.to = to;
    e.distance = dist;
    g.edges.push_back(e);
  }
  g.index();
  return g;
}

// 3-10 nodes, a quarter of them terminal, each edge to a random node (missing with probability
// `missing`), 0.5-5 m long.
Graph random_graph(Rng& rng, double missing) {
  const int n = 3 + static_cast<int>(rng.below(8));
  std::vector<NodeKind> kinds;
  std::vector<std::tuple<int, int, int, double>> edges;
  for (int i = 0; i < n; ++i) kinds.push_back(rng.bernoulli(0.25) ? NodeKind::Terminal : NodeKind::Branch);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < (kinds[static_cast<size_t>(i)] == NodeKind::Branch ? 2 : 1); ++d) {
      if (missing > 0.0 && rng.bernoulli(missing)) continue;
      edges.emplace_back(i, d, static_cast<int>(rng.below(static_cast<uint64_t>(n))), rng.uniform(0.5, 5.0));
    }
  return make_graph(kinds, edges);
}

// 0, 1, 3 branch, 2 terminal. By steps 0 -> 2 is "1" (5 m); by distance "01" (2 m).
Graph small_graph() {
  return make_graph({NodeKind::Branch, NodeKind::Branch, NodeKind::Terminal, NodeKind::Branch},
                    {{0, 0, 1, 1.0}, {0, 1, 2, 5.0}, {1, 0, 3, 1.0}, {1, 1, 2, 1.0}, {2, 0, 0, 2.0}, {3, 0, 0, 1.0}, {3, 1, 2, 0.5}});
}

struct Best {
  int steps = -1;
  double distance = std::numeric_limits<double>::infinity();  // least over programs of <= max_len steps
};

// Every binary program of 1..max_len steps executed on the graph: for each (from, to), the
// fewest steps and the least distance of a program ending at `to`.
std::vector<std::vector<Best>> brute_force(const Graph& g, int max_len) {
  std::vector<std::vector<Best>> best(g.nodes.size(), std::vector<Best>(g.nodes.size()));
  for (int from = 0; from < g.size(); ++from)
    for (int len = 1; len <= max_len; ++len)
      for (uint32_t bits = 0; bits < (1u << len); ++bits) {
        std::vector<uint8_t> program;
        for (int k = 0; k < len; ++k) program.push_back(static_cast<uint8_t>((bits >> k) & 1u));
        const std::vector<int> nodes = run_program(g, from, program);
        if (static_cast<int>(nodes.size()) != len + 1) continue;  // a missing edge
        double dist = 0.0;
        for (int k = 0; k < len; ++k) dist += g.edge(nodes[static_cast<size_t>(k)], program[static_cast<size_t>(k)])->distance;
        Best& b = best[static_cast<size_t>(from)][static_cast<size_t>(nodes.back())];
        if (b.steps < 0) b.steps = len;
        b.distance = std::min(b.distance, dist);
      }
  return best;
}

// BFS/DP routes against brute force over all binary programs up to max_len steps.
void expect_routes_match_brute_force(const Graph& g, int max_len) {
  const auto best = brute_force(g, max_len);
  for (int a = 0; a < g.size(); ++a)
    for (int b = 0; b < g.size(); ++b) {
      if (a == b) continue;
      const Best& bf = best[static_cast<size_t>(a)][static_cast<size_t>(b)];
      const std::optional<Route> by_steps = shortest_route(g, a, b, RouteMetric::Steps);
      const std::optional<Route> by_dist = shortest_route(g, a, b, RouteMetric::Distance, max_len);
      if (bf.steps < 0) {
        // Not reachable within max_len: neither is a route of at most max_len steps.
        EXPECT_FALSE(by_dist) << a << " -> " << b;
        if (by_steps) {
          EXPECT_GT(by_steps->steps(), max_len) << a << " -> " << b;
        }
        continue;
      }
      ASSERT_TRUE(by_steps) << a << " -> " << b;
      ASSERT_TRUE(by_dist) << a << " -> " << b;
      EXPECT_EQ(by_steps->steps(), bf.steps) << a << " -> " << b;
      EXPECT_NEAR(by_dist->distance, bf.distance, 1e-9) << a << " -> " << b;
      for (const Route* r : {&*by_steps, &*by_dist}) {
        const std::vector<int> nodes = run_program(g, a, r->program);
        EXPECT_EQ(nodes, r->nodes);
        EXPECT_EQ(nodes.back(), b);
      }
    }
}

TEST(graph_routes, SelfRouteIsEmpty) {
  const Graph g = small_graph();
  for (int n = 0; n < g.size(); ++n)
    for (RouteMetric m : {RouteMetric::Distance, RouteMetric::Steps}) {
      const std::optional<Route> r = shortest_route(g, n, n, m);
      ASSERT_TRUE(r);
      EXPECT_EQ(r->steps(), 0);
      EXPECT_TRUE(r->branch_plan.empty());
      EXPECT_EQ(r->nodes, std::vector<int>{n});
      EXPECT_EQ(r->distance, 0.0);
    }
}

TEST(graph_routes, MetricsDiffer) {
  const Graph g = small_graph();
  const auto steps = shortest_route(g, 0, 2, RouteMetric::Steps);
  const auto dist = shortest_route(g, 0, 2);  // the default: distance
  ASSERT_TRUE(steps && dist);
  EXPECT_EQ(program_string(steps->program), "1");
  EXPECT_DOUBLE_EQ(steps->distance, 5.0);
  EXPECT_EQ(program_string(dist->program), "01");
  EXPECT_DOUBLE_EQ(dist->distance, 2.0);
  // Within one step only the direct edge remains.
  const auto short_one = shortest_route(g, 0, 2, RouteMetric::Distance, 1);
  ASSERT_TRUE(short_one);
  EXPECT_EQ(program_string(short_one->program), "1");
  // Through the terminal node 2 the program holds a 0 there, and the branch plan leaves it out.
  const auto via_terminal = shortest_route(g, 1, 1);
  ASSERT_TRUE(via_terminal);
  EXPECT_EQ(via_terminal->steps(), 0);
  const auto r = shortest_route(g, 2, 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(program_string(r->program), "000");  // 2 -> 0 -> 1 -> 3
  EXPECT_EQ(program_string(r->branch_plan), "00");
  EXPECT_DOUBLE_EQ(r->distance, 4.0);
}

TEST(graph_routes, MatchBruteForceOnSmallGraph) { expect_routes_match_brute_force(small_graph(), 6); }

TEST(graph_routes, MatchBruteForceOnRandomGraphs) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    expect_routes_match_brute_force(random_graph(rng, 0.1), 6);  // a few edges missing
  }
}

// The judge of a travelled route, by hand on the small graph: 0 -1-> 2 is 5 m on the graph
// whatever the robot's odometry said; 0 -0-> 1 -1-> 2 is the shortest, 2 m.
TEST(graph_travelled, CountsEdgesAtTheGraphsDistance) {
  const Graph g = small_graph();
  const std::vector<int> direct{0, 2};
  const std::vector<uint8_t> d1{1};
  const std::vector<double> m1{4.2};
  const TravelledRoute r = travelled_route(g, direct, d1, m1);
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.steps, 1);
  EXPECT_EQ(r.off_graph, 0);
  const std::vector<int> via{0, 1, 2};
  const std::vector<uint8_t> d2{0, 1};
  const std::vector<double> m2{0.9, 0.8};
  EXPECT_DOUBLE_EQ(travelled_route(g, via, d2, m2).distance, shortest_route(g, 0, 2)->distance);
  // 0 -0-> 2 is not the graph's edge (it leads to 1), and node -1 is no node: both count at
  // their measured distance, as off the graph.
  const std::vector<int> odd{0, 2, -1, 0};
  const std::vector<uint8_t> d3{0, 0, 0};
  const std::vector<double> m3{0.7, 0.4, 0.3};
  const TravelledRoute o = travelled_route(g, odd, d3, m3);
  EXPECT_EQ(o.off_graph, 3);
  EXPECT_DOUBLE_EQ(o.distance, 1.4);
  EXPECT_THROW(travelled_route(g, odd, d1, m1), std::invalid_argument);
  EXPECT_THROW(travelled_route(g, {}, {}, {}), std::invalid_argument);
}

// No route travelled on the graph's edges is shorter than the judge's shortest route between
// its ends: an optimality ratio below 1 can only come from a transition off the graph.
TEST(graph_travelled, NeverShorterThanTheShortestRoute) {
  Rng rng(19);
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Graph g = random_graph(rng, 0.0);
    const int n = g.size();
    for (int k = 0; k < 20; ++k) {
      const int from = static_cast<int>(rng.below(static_cast<uint64_t>(n)));
      std::vector<uint8_t> program;
      for (uint64_t s = 1 + rng.below(8); s > 0; --s) program.push_back(static_cast<uint8_t>(rng.below(2)));
      const std::vector<int> nodes = run_program(g, from, program);
      program.resize(nodes.size() - 1);
      if (nodes.back() == from) continue;
      const std::vector<double> measured(program.size(), 0.01);  // odometry far below the graph's
      const TravelledRoute r = travelled_route(g, nodes, program, measured);
      ASSERT_EQ(r.off_graph, 0);
      const std::optional<Route> best = shortest_route(g, from, nodes.back());
      ASSERT_TRUE(best);
      EXPECT_GE(r.distance, best->distance - 1e-9) << from << " -> " << nodes.back() << " by " << program_string(program);
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(graph_routes, Reachability) {
  const Graph g = small_graph();
  const Reachability r = reachability(g, 15);
  EXPECT_EQ(r.min_steps[0][2], 1);
  EXPECT_EQ(r.min_steps[2][3], 3);
  EXPECT_EQ(r.pairs_within, 12);  // strongly connected
  EXPECT_DOUBLE_EQ(r.distance[0][2], 2.0);
  const Reachability r1 = reachability(g, 1);
  EXPECT_EQ(r1.min_steps[2][3], 3);
  EXPECT_EQ(r1.distance[2][3], -1.0);
  EXPECT_LT(r1.pairs_within, 12);
}

TEST(graph_routes, UnknownNodeThrows) {
  const Graph g = small_graph();
  EXPECT_THROW(shortest_route(g, 0, 9), std::out_of_range);
  EXPECT_THROW(shortest_route(g, -1, 0), std::out_of_range);
}

TEST(graph_locate, NearestWithinGates) {
  Graph g = small_graph();
  g.nodes[0].heading = 0.0;
  g.nodes[1] = g.nodes[0];  // same place, another arrival mode
  g.nodes[1].id = 1;
  g.nodes[1].heading = 0.5;
  g.locate_config = {0.4, 0.7854};
  EXPECT_EQ(g.locate({0.1, 0.0, 0.05}), 0);
  EXPECT_EQ(g.locate({0.1, 0.0, 0.45}), 1);
  EXPECT_EQ(g.locate({0.0, 0.0, 3.0}), std::nullopt);  // wrong heading
  EXPECT_EQ(g.locate({0.0, 0.5, 0.0}), std::nullopt);  // too far
  EXPECT_EQ(g.locate({2.0, 0.1, 0.0}), 2);
  EXPECT_EQ(g.locate({2.0, 0.1, 0.0}, NodeKind::Branch), std::nullopt);
}

TEST(graph_json, RoundTrip) {
  Graph g = small_graph();
  g.edges[0].path = {{0.0, 0.0}, {0.5, 0.25}};
  g.edges[0].outcomes = {{1, 3}, {2, 1}};
  g.edges[0].agreement = 0.75;
  const nlohmann::json j = to_json(g);
  const Graph back = graph_from_json(nlohmann::json::parse(j.dump()));
  ASSERT_EQ(back.size(), g.size());
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (int n = 0; n < g.size(); ++n) {
    EXPECT_EQ(back.nodes[static_cast<size_t>(n)].kind, g.nodes[static_cast<size_t>(n)].kind);
    for (int d = 0; d < 2; ++d) EXPECT_EQ(back.next(n, d), g.next(n, d));
  }
  EXPECT_DOUBLE_EQ(back.edges[0].agreement, 0.75);
  EXPECT_EQ(back.edges[0].outcomes.size(), 2u);
  EXPECT_EQ(back.edges[0].path.size(), 2u);
  EXPECT_EQ(back.workspace, "test");
  const nlohmann::json routes = routes_json(g, 15);
  EXPECT_EQ(routes.size(), 12u);
}

TEST(graph_json, MalformedInputNamesTheField) {
  nlohmann::json j = to_json(small_graph());
  auto message = [](const nlohmann::json& bad) {
    try {
      graph_from_json(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json bad = j;
  bad["nodes"][1]["kind"] = "junction";
  EXPECT_NE(message(bad).find("nodes[1].kind"), std::string::npos) << message(bad);
  bad = j;
  bad["edges"][2].erase("to");
  EXPECT_NE(message(bad).find("edges[2].to"), std::string::npos) << message(bad);
  bad = j;
  bad["edges"][0]["to"] = 42;
  EXPECT_NE(message(bad).find("out of range"), std::string::npos) << message(bad);
  bad = j;
  bad["edges"][4]["decision"] = 1;  // edges sorted by (from, decision): [4] is terminal node 2's
  EXPECT_NE(message(bad).find("terminal"), std::string::npos) << message(bad);
  EXPECT_NE(message(nlohmann::json::array()).find("not a JSON object"), std::string::npos);
}

TEST(graph_probe, DetectorPlanFollowsTheTerminalConvention) {
  const std::optional<Route> r = shortest_route(small_graph(), 2, 3);
  ASSERT_TRUE(r);
  branch_detector::DetectorConfig c = branch_detector::default_detector_config();
  c.plan_steps_terminals = true;
  EXPECT_EQ(program_string(detector_plan(*r, c)), "000");
  c.plan_steps_terminals = false;
  EXPECT_EQ(program_string(detector_plan(*r, c)), "00");
}

TEST(graph_probe, UnknownWorkspaceIsAClearError) {
  try {
    workspace::resolve_workspace("no-such-workspace", workspace::default_search_dirs());
    FAIL() << "no error";
  } catch (const workspace::WorkspaceError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-workspace"), std::string::npos) << e.what();
  }
}

TEST(graph_probe, BadConfigNamesTheField) {
  ProbeConfig c = default_probe_config();
  c.cluster.radius = -1.0;
  try {
    validate(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cluster.radius"), std::string::npos) << e.what();
  }
  c = default_probe_config();
  c.heading_gap = 2.0;  // wider than the heading gate
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// ---- the probe of the shipped workspaces (one probe per workspace, shared by the tests) ----

struct Probed {
  explicit Probed(workspace::Workspace w) : ws(std::move(w)) {}
  workspace::Workspace ws;
  ProbeConfig cfg;
  ProbeResult result;
};

// One probe per workspace, small enough for ASan (a few hundred events); CTest runs every test
// in its own process, so the checks of one probe share one test.
std::unique_ptr<Probed> probe_workspace(const std::string& name) {
  auto p = std::make_unique<Probed>(
      workspace::load_workspace(workspace::resolve_workspace(name, workspace::default_search_dirs()).string()));
  p->cfg = default_probe_config();
  p->cfg.seed = 3;
  p->cfg.starts = 3;
  p->cfg.wander_events = 100;
  p->cfg.trials_per_decision = 3;
  p->result = probe(p->ws.world, p->ws.name, p->ws.start, p->cfg);
  return p;
}

void check_GraphIsBuiltAndComplete(const Probed& p) {
  const Graph& g = p.result.graph;
  const ProbeStats& s = p.result.stats;
  ASSERT_GE(g.size(), 5);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(s.replay_mismatches, 0) << "a restored state did not replay its own event";
  EXPECT_EQ(s.stuck_trials, 0);
  int terminals = 0;
  for (const Node& n : g.nodes) {
    ASSERT_NE(g.edge(n.id, 0), nullptr) << "node " << n.id;
    if (n.kind == NodeKind::Branch) {
      ASSERT_NE(g.edge(n.id, 1), nullptr) << "branch node " << n.id << " lacks decision 1";
      EXPECT_EQ(g.edge(n.id, 1)->decision, 1);
    } else {
      ++terminals;
      EXPECT_EQ(g.edge(n.id, 1), g.edge(n.id, 0));  // one edge, the decision ignored
    }
    EXPECT_GE(n.visits, 1);
    EXPECT_LE(n.spread, p.cfg.cluster.radius);
  }
  EXPECT_GE(terminals, 2);
  EXPECT_EQ(static_cast<int>(p.result.node_states.size()), g.size());
  // Every node reaches another (the robot never gets stuck in one place).
  for (const Node& n : g.nodes) EXPECT_NE(g.next(n.id, 0), std::nullopt);
}

void check_TransitionsAgree(const Probed& p) {
  const ProbeStats& s = p.result.stats;
  // Where trials of one (node, decision) reach different nodes, almost always they reach the
  // same place in another arrival mode (a symmetric junction whose side is decided by
  // sub-millimetre offsets, e.g. the top of t-maze's stem): the place agreement is >= 95%;
  // the strict node agreement sits at about 0.95 on these two workspaces.
  EXPECT_GE(s.place_agreement(), 0.95) << s.agreeing_trials << "/" << s.trials;
  EXPECT_GE(s.agreement(), 0.93) << s.agreeing_trials << "/" << s.trials;
  EXPECT_GE(s.trials, 200);
}

void check_RecordedEventsLocateToTheirNode(const Probed& p) {
  EXPECT_EQ(p.result.stats.mislocated_visits, 0);
  ASSERT_FALSE(p.result.events.empty());
  for (const ProbeEvent& e : p.result.events) {
    EXPECT_EQ(p.result.graph.locate(e.pose, e.kind), e.node) << e.pose.x << ", " << e.pose.y << ", " << e.pose.yaw;
    EXPECT_EQ(p.result.graph.locate(e.pose), e.node);  // the kind is not needed to tell them apart
  }
  EXPECT_EQ(p.result.graph.locate({100.0, 100.0, 0.0}), std::nullopt);
  // The focus a trial's decision left is a direction within the profile's arc (80 degrees each
  // side); transfers to a side branch make some of them far off the heading.
  int off_heading = 0;
  for (const ProbeEvent& e : p.result.events) {
    if (e.from_event < 0) continue;
    EXPECT_TRUE(std::isfinite(e.focus) && std::abs(e.focus) <= 1.4) << e.focus;
    off_heading += std::abs(e.focus) > 0.5 ? 1 : 0;
  }
  EXPECT_GT(off_heading, 0);
}

void check_ShortestRoutesMatchBruteForce(const Probed& p) {
  const Graph& g = p.result.graph;
  for (int n = 0; n < g.size(); ++n) {
    const auto self = shortest_route(g, n, n);
    ASSERT_TRUE(self);
    EXPECT_TRUE(self->program.empty());
  }
  expect_routes_match_brute_force(g, 6);
  const Reachability r = reachability(g, 15);
  EXPECT_GT(r.pairs_within, 0);
}

void check_ShortestProgramsArriveInTheSimulator(const Probed& p) {
  const Graph& g = p.result.graph;
  // Random pairs whose distance-shortest route (<= 8 steps) uses only edges that every trial
  // agreed on: executing its plan from the saved state of the start node reaches, event by
  // event, the route's nodes.
  Rng rng(11);
  int tried = 0, arrived = 0;
  for (int attempt = 0; attempt < 400 && tried < 8; ++attempt) {
    const int a = static_cast<int>(rng.below(static_cast<uint64_t>(g.size())));
    const int b = static_cast<int>(rng.below(static_cast<uint64_t>(g.size())));
    if (a == b) continue;
    const std::optional<Route> r = shortest_route(g, a, b, RouteMetric::Distance, 8);
    if (!r || r->steps() < 2) continue;
    bool sure = true;
    for (size_t k = 0; k < r->program.size(); ++k) sure = sure && g.edge(r->nodes[k], r->program[k])->agreement == 1.0;
    if (!sure) continue;
    ++tried;
    const std::vector<ChainEvent> events =
        execute(p.ws.world, p.cfg.chain, p.result.node_states[static_cast<size_t>(a)],
                detector_plan(*r, p.cfg.chain.detector), r->steps() + 1);
    ASSERT_EQ(static_cast<int>(events.size()), r->steps() + 1);
    std::vector<int> seen;
    for (const ChainEvent& e : events) seen.push_back(g.locate(e.pose).value_or(-1));
    EXPECT_EQ(seen, r->nodes) << a << " -> " << b << " program " << program_string(r->program);
    arrived += seen.back() == b ? 1 : 0;
  }
  std::cout << p.ws.name << ": " << g.size() << " nodes, " << g.edges.size() << " edges, agreement "
            << p.result.stats.agreement() << " (place " << p.result.stats.place_agreement() << "), " << arrived << "/"
            << tried << " routes executed arrived\n";
  EXPECT_GE(tried, 5);
  EXPECT_EQ(arrived, tried);
}

// The terminal node nearest a dead end's far wall.
int terminal_near(const Graph& g, double x, double y) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Node& n : g.nodes) {
    const double d = std::hypot(n.x - x, n.y - y);
    if (n.kind == NodeKind::Terminal && d < best_d) best = n.id, best_d = d;
  }
  return best;
}

// t-maze is a tree, so the shortest route between two dead ends is the corridor between them,
// whose length is known by hand from the map (deploy/workspaces/t-maze.workspace.txtpb): the
// terminal point lies about 0.5 m (the terminal range) before a dead end's far wall, on the
// corridor's centre line.
void check_HandKnownRoutesOfTMaze(const Probed& p) {
  const Graph& g = p.result.graph;
  const int left = terminal_near(g, -3.5, 4.5), right = terminal_near(g, 3.5, 4.5), bottom = terminal_near(g, 0.0, -1.0);
  ASSERT_TRUE(left >= 0 && right >= 0 && bottom >= 0);
  ASSERT_TRUE(left != right && right != bottom && left != bottom);
  // Along the centre lines: x -3 .. 3 at y 4.5 (6 m, straight); L or R to B also y 4.5 .. -0.5
  // at x 0 (8 m, less what the turn at the T cuts of its corner: at most 0.6 m).
  struct Known {
    int from, to;
    double least, most;  // m
  };
  for (const Known& k : {Known{left, right, 5.8, 6.2}, Known{right, left, 5.8, 6.2}, Known{left, bottom, 7.4, 8.05},
                         Known{bottom, right, 7.4, 8.05}}) {
    const std::optional<Route> r = shortest_route(g, k.from, k.to);
    ASSERT_TRUE(r) << k.from << " -> " << k.to;
    EXPECT_GE(r->distance, k.least) << k.from << " -> " << k.to << " by " << program_string(r->program);
    EXPECT_LE(r->distance, k.most) << k.from << " -> " << k.to << " by " << program_string(r->program);
    // On the way it meets no other dead end.
    for (size_t i = 1; i + 1 < r->nodes.size(); ++i) EXPECT_FALSE(g.nodes[static_cast<size_t>(r->nodes[i])].kind == NodeKind::Terminal);
  }
}

std::unique_ptr<Probed> check_probe(const std::string& name) {
  std::unique_ptr<Probed> p = probe_workspace(name);
  {
    SCOPED_TRACE("graph built and complete");
    check_GraphIsBuiltAndComplete(*p);
  }
  {
    SCOPED_TRACE("transitions agree");
    check_TransitionsAgree(*p);
  }
  {
    SCOPED_TRACE("recorded events locate to their node");
    check_RecordedEventsLocateToTheirNode(*p);
  }
  {
    SCOPED_TRACE("shortest routes match brute force");
    check_ShortestRoutesMatchBruteForce(*p);
  }
  {
    SCOPED_TRACE("shortest programs arrive in the simulator");
    check_ShortestProgramsArriveInTheSimulator(*p);
  }
  return p;
}

TEST(graph_probe, TMaze) {
  const std::unique_ptr<Probed> p = check_probe("t-maze");
  SCOPED_TRACE("hand-known routes");
  check_HandKnownRoutesOfTMaze(*p);
}
TEST(graph_probe, PaperRoom) { check_probe("paper-room"); }

// ---- the command line ----

struct CliRun {
  int status = -1;
  std::string output;
};

CliRun run_cli(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("graph_test_cli_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(SITUATED_BIN_DIR) + "/situated " + args + " > " + out.string() + " 2>&1";
  CliRun r;
  const int rc = std::system(cmd.c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(out);
  r.output.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(out);
  return r;
}

TEST(graph_cli, HelpAndUnknownWorkspace) {
  const CliRun help = run_cli("map graph --help");
  EXPECT_EQ(help.status, 0) << help.output;
  EXPECT_NE(help.output.find("--workspace"), std::string::npos);
  EXPECT_NE(help.output.find("--plot"), std::string::npos);
  const CliRun bad = run_cli("map graph --workspace no-such-workspace --out /dev/null");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("no-such-workspace"), std::string::npos) << bad.output;
}

TEST(graph_cli, WritesGraphJsonAndMapShowStillWorks) {
  const fs::path dir = fs::temp_directory_path() / ("graph_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CliRun r = run_cli("map graph --workspace t-maze --starts 2 --wander-events 60 --trials 2 --check-pairs 10 --quiet --out " +
                        (dir / "graph.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir / "graph.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const Graph g = graph_from_json(j);
  EXPECT_GE(g.size(), 5);
  EXPECT_EQ(j["workspace"], "t-maze");
  for (const char* key : {"probe", "stats", "routes", "min_steps", "route_metric"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["stats"]["tau_max"], 15);
  EXPECT_EQ(j["probe"]["starts"], 2);
  EXPECT_LE(j["stats"]["route_check"]["pairs"].get<int>(), 10);  // sampled pairs that have a route
  const CliRun show = run_cli("map show --workspace t-maze --json " + (dir / "map.json").string());
  EXPECT_EQ(show.status, 0) << show.output;
  EXPECT_TRUE(fs::exists(dir / "map.json"));
  fs::remove_all(dir);
}

TEST(graph_cli, SetGivesTheRobotOfTheRunAndBadEntriesAreNamed) {
  const fs::path dir = fs::temp_directory_path() / ("graph_test_set_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string common = "map graph --workspace t-maze --starts 2 --wander-events 60 --trials 2 --check-pairs 0 --quiet --out " +
                             (dir / "graph.json").string();
  const CliRun r = run_cli(common + " --set world_simulator.range_finder.beams=48");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir / "graph.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["probe"]["range_finder"]["beams"], 48) << j["probe"].dump();
  const CliRun bad = run_cli(common + " --set sensor_driver.profile.no_such_parameter=1");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("no_such_parameter"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace situated::graph
