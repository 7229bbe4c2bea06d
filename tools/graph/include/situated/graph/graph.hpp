#pragma once
// The ground-truth topological graph of a workspace as the robot experiences it (evaluation
// only: nothing here reaches the robot's learning or planning).
//
// A node is a place where the branch detector emits an event, together with the heading of
// arrival: the same junction reached from two directions is two nodes, because the range
// finder sees two different things there. A branch node has two outgoing edges, decision 0
// (stay with the focus) and 1 (transfer to the new maximum); a terminal node (dead end, 180
// degree turn, no decision) has one, decision 0.
//
// Steps and programs. One step is one event passed (branch or terminal), as in the RNN's
// sensory-motor sequence and the paper's tau. A program holds one decision per step, from the
// start node's event to the event before the goal's; its entries at terminal nodes are 0 and
// ignored when it is executed on the graph. The branch detector's plan (Detector::set_plan) is
// the program itself when terminal points take a plan entry (DetectorConfig::
// plan_steps_terminals, the default), else only the entries at branch nodes: Route::branch_plan
// (probe.hpp: detector_plan picks the one for a detector config).
//
// Built by probing the noise-free simulator (situated/graph/probe.hpp); read and written as
// graph.json (to_json / graph_from_json).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace situated::graph {

enum class NodeKind : uint8_t { Branch = 0, Terminal = 1 };
const char* to_string(NodeKind kind);

struct Point {
  double x = 0.0, y = 0.0;  // m, world frame
};

struct Node {
  int id = 0;
  NodeKind kind = NodeKind::Branch;
  double x = 0.0, y = 0.0;  // m, mean true position of the robot at the node's events
  double heading = 0.0;     // rad, circular mean of the robot's yaw at them (arrival heading)
  int visits = 0;           // events of the probe assigned to the node
  int place = 0;            // nodes of one place (position cluster) differ only in their arrival heading
  double spread = 0.0;      // m, largest distance of one of them from (x, y)
  double heading_spread = 0.0;  // rad, largest heading difference of one of them from `heading`
};

struct Edge {
  int from = 0;
  int decision = 0;          // 0 or 1 at a branch node; 0 at a terminal node
  int to = 0;
  double distance = 0.0;     // m, mean true path length of the trials that reached `to`
  double agreement = 1.0;    // fraction of the trials of (from, decision) that reached `to`
  int trials = 0;            // trials of (from, decision)
  struct Outcome {
    int to = -1;             // next node, -1: no event within the probe's scan limit
    int count = 0;           // trials that reached it
  };
  std::vector<Outcome> outcomes;  // every next node the trials of (from, decision) reached, most first
  std::vector<Point> path;   // the robot's true path of one such trial (for plots), may be empty
};

// The pose of the robot at an event, as /ground_truth gives it.
struct Pose {
  double x = 0.0, y = 0.0;  // m
  double yaw = 0.0;         // rad
};

struct LocateConfig {
  double radius = 0.4;       // m, an event belongs to a node whose position is this close ...
  double heading = 0.7854;   // rad, ... and whose heading is this close (45 degrees)
};

class Graph {
 public:
  std::string workspace;     // workspace name
  std::vector<Node> nodes;   // nodes[i].id == i
  std::vector<Edge> edges;   // sorted by (from, decision)
  LocateConfig locate_config;

  // Builds the (node, decision) index; call after changing nodes or edges.
  void index();
  int size() const { return static_cast<int>(nodes.size()); }
  bool is_branch(int node) const { return nodes.at(static_cast<size_t>(node)).kind == NodeKind::Branch; }
  // The edge taken from `node` with `decision` (the decision is ignored at a terminal node);
  // nullptr when the probe found none.
  const Edge* edge(int node, int decision) const;
  std::optional<int> next(int node, int decision) const;

  // The node an event at `pose` belongs to: among the nodes (of the given kind if one is given)
  // within locate_config.radius of its position and locate_config.heading of its heading, the
  // one nearest in (d / radius)^2 + (heading difference / heading)^2; none when no node is that
  // close. (Two arrival modes at one place are told apart by the heading term.)
  std::optional<int> locate(const Pose& pose, std::optional<NodeKind> kind = std::nullopt) const;

 private:
  std::vector<int> edge_of_;  // 2 * node + decision -> index into edges, -1 none
};

// Executes a program on the graph from `from`: the nodes visited, `from` first, one more per
// step; stops early (shorter result) where an edge is missing.
std::vector<int> run_program(const Graph& g, int from, std::span<const uint8_t> program);

enum class RouteMetric : uint8_t {
  Distance = 0,  // least total travel distance (m), ties by fewer steps: the default, "route length"
  Steps = 1,     // fewest steps, ties by less distance
};

struct Route {
  std::vector<uint8_t> program;  // one decision per step (0 at terminal nodes)
  std::vector<uint8_t> branch_plan;  // the decisions at branch nodes only (detector with plan_steps_terminals off)
  std::vector<int> nodes;        // from ... to, program.size() + 1 entries
  double distance = 0.0;         // m, total travel distance
  double reliability = 1.0;      // product of the agreements of its edges: the probe's estimate of arriving
  int steps() const { return static_cast<int>(program.size()); }
};

// The shortest route from `from` to `to` of at most max_steps steps (< 0: no limit) under the
// metric; the route from a node to itself is empty. Ties between equal routes are broken toward
// the lexicographically smallest program, so the answer is reproducible.
std::optional<Route> shortest_route(const Graph& g, int from, int to, RouteMetric metric = RouteMetric::Distance,
                                    int max_steps = -1);

// A route the robot travelled, measured on the graph's own metric, so that it can be held
// against shortest_route: each transition (nodes[k], decisions[k]) -> nodes[k + 1] that is the
// graph's edge counts at the edge's distance; one that is not (a rarer outcome of an uncertain
// pair, or an event that no node holds, node -1) counts at its measured distance measured[k]
// and as off the graph. With no transition off the graph the distance is never below the
// shortest route's between the same nodes.
struct TravelledRoute {
  double distance = 0.0;  // m
  int steps = 0;
  int off_graph = 0;      // transitions that are not an edge of the graph
};
// nodes: one per event, the start first; decisions and measured: one per transition
// (nodes.size() - 1 entries each). Throws std::invalid_argument when the sizes disagree.
TravelledRoute travelled_route(const Graph& g, std::span<const int> nodes, std::span<const uint8_t> decisions,
                               std::span<const double> measured);

// All pairs: min_steps[a][b] (-1: unreachable), and distance[a][b] of the distance-shortest
// route within tau_max steps (-1: not reachable within tau_max).
struct Reachability {
  int tau_max = 15;                             // steps, paper: tau_max = 15
  std::vector<std::vector<int>> min_steps;
  std::vector<std::vector<double>> distance;    // m
  int pairs_within = 0;                         // ordered pairs a != b with min_steps <= tau_max
};
Reachability reachability(const Graph& g, int tau_max = 15);

std::string program_string(std::span<const uint8_t> program);  // "0110"

// graph.json: {workspace, nodes, edges, locate, ...}; `extra` fields (probe settings, stats,
// routes) are merged in by the caller.
nlohmann::json to_json(const Graph& g);
// Reads what to_json wrote; throws std::runtime_error naming the field when malformed.
Graph graph_from_json(const nlohmann::json& j);
// The distance-shortest routes within tau_max between all ordered pairs (a != b), as JSON
// [{from, to, steps, distance, reliability, program, branch_plan, min_steps}].
nlohmann::json routes_json(const Graph& g, int tau_max = 15);

}  // namespace situated::graph
