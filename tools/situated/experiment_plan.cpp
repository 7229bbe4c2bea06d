// situated experiment plan: learn (the protocol of experiment learn), then K goals: each is a
// node of the true graph reachable within tau_max from where the robot is, given to the
// planner as the sensory image the robot itself met there; the robot stops, plans, executes,
// and the true graph judges the route. Writes DIR/planning.json.
#include "experiment_plan.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "command.hpp"
#include "plots.hpp"
#include "experiment_common.hpp"
#include "held_robot.hpp"
#include "learn_session.hpp"
#include "true_poses.hpp"
#include "situated/core/random.hpp"
#include "situated/graph/probe.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Where a plan's predictions part from what the robot met. Each predicted step k (p-hat at
// the event n+2+k, after the program's k-th decision at n+1+k) is read as the node whose image
// is nearest to it (Euclidean), beside the node the robot really was at; the first step where
// they differ is where the model went wrong, -1 when every step the robot has met so far was
// read as the right node.
struct PredictionCheck {
  json predicted = json::array(), actual = json::array();
  std::vector<double> max_error;     // largest unit error per step
  std::vector<int> predicted_node, actual_node;
  int first_wrong = -1;
};
PredictionCheck check_predictions(const std::vector<float>& predicted, size_t units, uint32_t n,
                                  const std::deque<learn::Input>& inputs,
                                  const std::vector<std::optional<learn_eval::Vec>>& images,
                                  const std::function<std::optional<int>(uint32_t)>& node_of) {
  PredictionCheck c;
  if (units == 0 || predicted.size() % units != 0) return c;
  const auto nearest = [&](const float* q) {
    int best = -1;
    double best_d = 0.0;
    for (size_t b = 0; b < images.size(); ++b) {
      if (!images[b] || images[b]->size() != units) continue;
      double d = 0.0;
      for (size_t i = 0; i < units; ++i) d += (q[i] - (*images[b])[i]) * (q[i] - (*images[b])[i]);
      if (best < 0 || d < best_d) best = static_cast<int>(b), best_d = d;
    }
    return best;
  };
  for (size_t k = 0; k < predicted.size() / units; ++k) {
    const uint32_t seq = n + 2 + static_cast<uint32_t>(k);
    const auto in = std::find_if(inputs.rbegin(), inputs.rend(), [&](const learn::Input& i) { return i.seq == seq; });
    const std::optional<int> node = node_of(seq);
    if (in == inputs.rend() || in->p.size() != units || !node) break;
    const float* q = predicted.data() + k * units;
    double worst = 0.0;
    for (size_t i = 0; i < units; ++i) worst = std::max(worst, std::abs(static_cast<double>(q[i]) - in->p[i]));
    c.predicted.push_back(std::vector<float>(q, q + units));
    c.actual.push_back(in->p);
    c.max_error.push_back(worst);
    c.predicted_node.push_back(nearest(q));
    c.actual_node.push_back(*node);
    if (c.first_wrong < 0 && c.predicted_node.back() != *node) c.first_wrong = static_cast<int>(k);
  }
  return c;
}


// A program walked through the true graph from `start` (terminal nodes take their entry and
// go on by decision 0): the nodes passed, the distance and the robot's path along the edges.
struct GraphWalk {
  std::vector<int> nodes;
  double distance = 0.0;
  std::vector<graph::Point> path;
  bool complete = true;  // every (node, decision) had an edge
};
GraphWalk walk(const graph::Graph& g, int start, const std::string& program) {
  GraphWalk w;
  w.nodes.push_back(start);
  int at = start;
  for (char c : program) {
    const int x = g.nodes[static_cast<size_t>(at)].kind == graph::NodeKind::Terminal ? 0 : (c == '1' ? 1 : 0);
    const graph::Edge* e = g.edge(at, x);
    if (e == nullptr) {
      w.complete = false;
      break;
    }
    w.distance += e->distance;
    w.path.insert(w.path.end(), e->path.begin(), e->path.end());
    at = e->to;
    w.nodes.push_back(at);
  }
  return w;
}

// Fig. 11's verdict on one program: where it ends in the true graph against the goal.
std::string verdict(const GraphWalk& w, int goal, double shortest) {
  if (!w.complete || w.nodes.back() != goal) return "wrong goal";
  return w.distance <= shortest * 1.05 + 1e-9 ? "optimal" : "redundant";
}

// Each input of the robot's travel with the node it was met at and, when the event before it
// was located too, the node it came from (the transition that led to it).
struct LocatedInput {
  const learn::Input* in;
  std::optional<int> node, from;
};
std::vector<LocatedInput> locate_inputs(const std::deque<learn::Input>& inputs, uint32_t last_seq,
                                        const std::function<std::optional<int>(uint32_t)>& node_of) {
  std::vector<LocatedInput> r;
  r.reserve(inputs.size());
  for (const learn::Input& in : inputs) {
    if (in.seq > last_seq) break;
    const std::optional<int> node = node_of(in.seq);
    const bool follows = !r.empty() && in.seq == r.back().in->seq + 1;
    r.push_back({&in, node, node && follows ? r.back().node : std::nullopt});
  }
  return r;
}

// How well the first `samples` inputs (the training set) cover the true graph's transitions
// (distinct from -> to pairs): those seen at all, once, at most twice; and transitions seen that
// the graph does not have (an event located at an unexpected node).
json edge_coverage(const std::vector<LocatedInput>& located, size_t samples, const graph::Graph& g) {
  std::set<std::pair<int, int>> transitions;
  for (const graph::Edge& e : g.edges) transitions.insert({e.from, e.to});
  std::map<std::pair<int, int>, int> count;
  for (size_t k = 0; k < located.size() && k < samples; ++k)
    if (located[k].from) ++count[{*located[k].from, *located[k].node}];
  int seen = 0, once = 0, twice = 0, foreign = 0;
  for (const auto& [edge, n] : count) {
    if (!transitions.count(edge)) {
      ++foreign;
      continue;
    }
    ++seen;
    once += n == 1 ? 1 : 0;
    twice += n <= 2 ? 1 : 0;
  }
  return json{{"samples", samples}, {"graph_transitions", transitions.size()}, {"transitions_seen", seen},
              {"transitions_seen_once", once}, {"transitions_seen_at_most_twice", twice},
              {"transitions_not_in_the_graph", foreign}};
}

// How much the input met at the end of one edge varies between visits (where along the approach
// the branch was detected, hence the profile, the Kohonen winner, the distance): mean square
// deviation per unit from the edge's (and, coarser, the node's) mean input over the travel. Not
// a bound on the model's error: part of it is predictable from a longer history than one edge.
json input_spread(const std::vector<LocatedInput>& located) {
  std::map<std::pair<int, int>, std::vector<const learn::Input*>> by_edge;
  std::map<int, std::vector<const learn::Input*>> by_node;
  for (const LocatedInput& l : located) {
    if (l.node) by_node[*l.node].push_back(l.in);
    if (l.from) by_edge[{*l.from, *l.node}].push_back(l.in);
  }
  // The mean over all units, and per unit.
  const auto spread = [](const auto& groups) {
    double sum = 0.0;
    size_t values = 0;
    std::vector<double> per_unit;
    size_t members_seen = 0;
    for (const auto& [key, members] : groups) {
      if (members.empty()) continue;
      const size_t units = members.front()->p.size();
      std::vector<double> mean(units, 0.0);
      for (const learn::Input* m : members)
        for (size_t i = 0; i < units && i < m->p.size(); ++i) mean[i] += m->p[i] / static_cast<double>(members.size());
      if (per_unit.size() < units) per_unit.resize(units, 0.0);
      for (const learn::Input* m : members) {
        ++members_seen;
        for (size_t i = 0; i < units && i < m->p.size(); ++i) {
          sum += (m->p[i] - mean[i]) * (m->p[i] - mean[i]);
          per_unit[i] += (m->p[i] - mean[i]) * (m->p[i] - mean[i]);
          ++values;
        }
      }
    }
    for (double& u : per_unit) u /= static_cast<double>(std::max<size_t>(members_seen, 1));
    return json{{"mean", values ? sum / static_cast<double>(values) : std::nan("")}, {"per_unit", per_unit}};
  };
  size_t events = 0;
  for (const auto& [key, members] : by_edge) events += members.size();
  return json{{"per_edge", spread(by_edge)}, {"per_node", spread(by_node)}, {"edges_seen", by_edge.size()}, {"events", events}};
}

json run_pairs(const PlanOptions& o, const graph::Graph& g, const graph::Reachability& reach, learn::Observer& obs,
               ServiceSet& services, TruePoses& truth, dds::Writer<msgs::Goal>& goal_out,
               dds::Writer<msgs::DetectorGate>& gate_out, uint32_t held_through, uint64_t seed) {
  Rng rng(seed * 7919 + 13);
  HeldRobot robot(obs, services, truth, gate_out, held_through);
  auto node_of = [&](uint32_t seq) -> std::optional<int> {
    auto it = truth.events.find(seq);
    if (it == truth.events.end() || !it->second.pose) return std::nullopt;
    return g.locate(*it->second.pose);
  };
  // The mean of a vector of each event (its seq, the vector) over the events located at each node.
  auto node_means = [&](const std::vector<std::pair<uint32_t, const learn_eval::Vec*>>& items) {
    std::vector<learn_eval::Vec> sum(static_cast<size_t>(g.size()));
    std::vector<int> count(static_cast<size_t>(g.size()), 0);
    for (const auto& [seq, v] : items) {
      const std::optional<int> node = node_of(seq);
      if (!node) continue;
      learn_eval::Vec& s = sum[static_cast<size_t>(*node)];
      if (s.empty()) s.assign(v->size(), 0.0);
      for (size_t i = 0; i < s.size(); ++i) s[i] += (*v)[i];
      ++count[static_cast<size_t>(*node)];
    }
    std::vector<std::optional<learn_eval::Vec>> means(static_cast<size_t>(g.size()));
    for (size_t b = 0; b < means.size(); ++b) {
      if (count[b] == 0) continue;
      for (double& v : sum[b]) v /= count[b];
      means[b] = std::move(sum[b]);
    }
    return means;
  };
  // The goal images: the mean sensory input the robot met at each node, from its own travel.
  auto goal_images = [&] {
    std::vector<std::pair<uint32_t, const learn_eval::Vec*>> items;
    for (const learn::Input& in : obs.inputs) items.emplace_back(in.seq, &in.p);
    return node_means(items);
  };
  // The goal contexts (beyond the paper): the mean context the situator had at each node's
  // situated events under the newest model (a context of an older model means nothing to it), in
  // its last episode, which began at a named input (the last test travel's RESET) and so is the
  // same whenever the model came; each event once.
  auto goal_contexts = [&] {
    const uint32_t newest = obs.newest_model();
    uint32_t episode = 0;
    for (const learn::Sit& s : obs.sits)
      if (s.model_version == newest) episode = std::max(episode, s.episode);
    std::vector<std::pair<uint32_t, const learn_eval::Vec*>> items;
    std::set<uint32_t> seen;
    for (const learn::Sit& s : obs.sits)
      if (s.situated && s.model_version == newest && s.episode == episode && seen.insert(s.seq).second)
        items.emplace_back(s.seq, &s.context);
    return node_means(items);
  };


  // The inputs up to the event the robot is held at for the first goal (and all of them in).
  const uint32_t first_held = robot.held();
  const std::vector<LocatedInput> located = locate_inputs(obs.inputs, first_held, node_of);
  json inputs = input_spread(located);
  inputs["training_coverage"] = edge_coverage(located, parse_size_list(o.learn.trials, "--trials", 2).back(), g);
  const json& cov = inputs["training_coverage"];
  std::cerr << "  training set coverage of the true graph: " << cov["transitions_seen"] << " of "
            << cov["graph_transitions"] << " transitions in the first " << cov["samples"] << " samples ("
            << cov["transitions_seen_once"] << " seen once, " << cov["transitions_seen_at_most_twice"]
            << " at most twice, " << cov["transitions_not_in_the_graph"] << " not in the graph)\n";
  std::string per_unit;
  for (const json& v : inputs["per_edge"]["per_unit"])
    per_unit += (per_unit.empty() ? "" : " ") + fixed(number_or_nan(v), 4);
  std::cerr << "  input spread (mean square deviation per unit from each edge's mean input): "
            << fixed(number_or_nan(inputs["per_edge"]["mean"]), 4)
            << " (units " << per_unit << ") over " << inputs["events"] << " events, " << inputs["edges_seen"]
            << " edges\n";
  json rows = json::array();
  std::vector<double> ratios, plan_ms;
  int successes = 0, reached_any = 0, lookalikes = 0, below_one = 0, off_graph_routes = 0;
  std::map<std::string, int> misses{{"model error", 0}, {"cost", 0}, {"unjudged", 0}};
  int redraws = 0, empty_draws = 0, distinguishable = -1;
  constexpr int kMaxRedraws = 3;  // per goal asked for, at most
  for (int k = 0; k < o.pairs; ++k) {
    const uint32_t goal_id = static_cast<uint32_t>(k + 1);
    // Where the robot is: the node of the event it is held at.
    const std::optional<int> here = node_of(robot.held());
    // A goal the robot can tell apart: no other node's image within the situator's threshold
    // in every unit (two nodes that look alike are one goal to the robot; --ambiguous-goals
    // allows them, judged by the node).
    const std::vector<std::optional<learn_eval::Vec>> images = goal_images();
    // Nodes b and c look alike: both have an image and they are within goal_distinct in every unit.
    auto alike = [&](int b, int c) {
      if (!images[static_cast<size_t>(b)] || !images[static_cast<size_t>(c)]) return false;
      double worst = 0.0;
      for (size_t i = 0; i < images[static_cast<size_t>(b)]->size(); ++i)
        worst = std::max(worst, std::abs((*images[static_cast<size_t>(b)])[i] - (*images[static_cast<size_t>(c)])[i]));
      return worst <= o.goal_distinct;
    };
    auto distinct = [&](int b) {
      for (int c = 0; c < g.size(); ++c)
        if (c != b && alike(b, c)) return false;
      return true;
    };
    std::vector<int> candidates;
    for (int b = 0; b < g.size(); ++b)
      if (b != *here && images[static_cast<size_t>(b)] && (o.ambiguous_goals || distinct(b)) &&
          reach.min_steps[static_cast<size_t>(*here)][static_cast<size_t>(b)] >= 1 &&
          reach.min_steps[static_cast<size_t>(*here)][static_cast<size_t>(b)] <= o.tau_max - 1)
        candidates.push_back(b);
    if (k == 0) {
      int told = 0;
      for (int b = 0; b < g.size(); ++b) told += images[static_cast<size_t>(b)] && distinct(b) ? 1 : 0;
      distinguishable = told;
      std::cerr << "  " << told << " of " << g.size() << " nodes have an image no other node's is within "
                << o.goal_distinct << " of\n";
    }
    if (candidates.empty()) {
      robot.go_on(1);
      robot.held();
      if (++empty_draws > kMaxRedraws * o.pairs) break;
      --k;
      continue;
    }
    const int goal = candidates[rng.below(candidates.size())];
    const learn_eval::Vec image = images[static_cast<size_t>(goal)].value();  // candidates have one
    msgs::Goal m{};
    m.id = goal_id;
    m.active = true;
    std::vector<float> pf(image.begin(), image.end());
    msgs::borrow(m.p, pf);
    const bool has_lookalike = !distinct(goal);  // only with --ambiguous-goals
    const bool send_context = o.goal_context == "always" || (o.goal_context == "lookalike" && has_lookalike);
    const std::optional<learn_eval::Vec> context =
        send_context ? goal_contexts()[static_cast<size_t>(goal)] : std::optional<learn_eval::Vec>();
    std::vector<float> cf = context ? std::vector<float>(context->begin(), context->end()) : std::vector<float>();
    msgs::borrow(m.context, cf);
    std::string src = "node " + std::to_string(goal);
    m.source = src.data();
    goal_out.write(m);
    // The planner's program for this goal, then its DONE (or give up after many events). The
    // robot goes on from each event once the planner has answered it.
    const uint32_t first_seq = truth.events.rbegin()->first;
    robot.go_on(1, goal_id);
    const TruePoses::PlanMsg* made = nullptr;
    const TruePoses::PlanMsg* done = nullptr;
    const uint32_t budget = static_cast<uint32_t>(o.tau_max) * 3 + 40;  // events
    size_t plans_seen = 0;
    std::optional<uint32_t> answered;  // the last event the planner answered for this goal
    auto held_since = std::chrono::steady_clock::now();
    std::optional<uint32_t> held_at;
    obs.pump_until(services, [&] {
      for (; plans_seen < truth.plans.size(); ++plans_seen) {
        const TruePoses::PlanMsg& p = truth.plans[plans_seen];
        if (p.goal_id != goal_id) continue;
        if (!made && p.status == msgs::plan_status::kNew) made = &p;
        if (p.status == msgs::plan_status::kDone) done = &p;
        answered = p.situation_seq;
      }
      if (done != nullptr) return true;
      const std::optional<uint32_t> at = robot.waiting_at();
      if (!at) return false;
      if (*at > first_seq + budget) return true;
      if (at != held_at) {
        held_at = at;
        held_since = std::chrono::steady_clock::now();
      }
      // Its answer is in (or, should it never come, after a generous wait): go on.
      constexpr auto kNoAnswer = std::chrono::seconds(20);
      const bool late = std::chrono::steady_clock::now() - held_since > kNoAnswer;
      if (late) std::cerr << "  goal " << goal_id << ": no plan for event " << *at << ", going on\n";
      if ((answered && *answered == *at) || late) robot.go_on(1, goal_id);
      return false;
    });
    json row{{"goal_id", goal_id}, {"goal_node", goal}, {"robot_node_when_given", *here},
             {"goal_has_lookalike", has_lookalike},
             {"goal_context_units", cf.size()}};
    msgs::Goal cancel{};
    cancel.id = goal_id;
    cancel.active = false;
    std::string none = "cancel";
    cancel.source = none.data();
    // Copy what the rows need before more plans arrive (the vector grows).
    const std::optional<TruePoses::PlanMsg> made_v = made ? std::optional<TruePoses::PlanMsg>(*made) : std::nullopt;
    const std::optional<TruePoses::PlanMsg> done_v = done ? std::optional<TruePoses::PlanMsg>(*done) : std::nullopt;
    goal_out.write(cancel);
    if (!made_v || !done_v) {
      row["result"] = made_v ? "not finished" : "no plan (never situated)";
      row["success"] = false;
      rows.push_back(row);
      continue;
    }
    const uint32_t n = made_v->situation_seq, d = done_v->situation_seq;
    if (d < n || d - n > budget) throw std::runtime_error("plan answers out of order for goal " + std::to_string(goal_id));
    obs.pump_until(services, [&] { return truth.events.count(d) > 0 && !obs.inputs.empty() && obs.inputs.back().seq >= d; });
    const std::optional<int> start = node_of(n + 1), arrived = node_of(d);
    if (start && *start == goal && redraws < kMaxRedraws * o.pairs) {
      // The robot moved on to the goal itself before it planned: no route to judge; draw again.
      ++redraws;
      --k;
      robot.go_on(3);
      continue;
    }
    // The route from the event after the plan's to the last: its nodes, the decision taken at
    // each, the measured length of each leg.
    std::vector<int> visited;
    std::vector<uint8_t> decisions;
    std::vector<double> legs;
    double length = 0.0;
    for (uint32_t s = n + 1; s <= d; ++s) {
      visited.push_back(node_of(s).value_or(-1));
      if (s == n + 1) continue;
      const auto ev = truth.events.find(s), before = truth.events.find(s - 1);
      legs.push_back(ev != truth.events.end() ? ev->second.distance : 0.0);
      decisions.push_back(before != truth.events.end() ? before->second.decision : 0);
      length += legs.back();
    }
    const graph::TravelledRoute travelled = graph::travelled_route(g, visited, decisions, legs);
    const bool success = arrived && *arrived == goal;
    // A miss at a node the robot cannot tell from the goal (only possible with --ambiguous-goals):
    // it went where p_d is seen.
    const bool lookalike = !success && arrived && alike(*arrived, goal);
    const bool reached = std::find(visited.begin(), visited.end(), goal) != visited.end();
    row["program"] = made_v->program;
    row["planned_at_seq"] = n;
    row["plan_ms"] = made_v->plan_ms;
    row["cost"] = made_v->cost;
    row["start_node"] = start ? json(*start) : json(nullptr);
    row["arrived_node"] = arrived ? json(*arrived) : json(nullptr);
    row["visited"] = visited;
    row["success"] = success;
    row["arrived_lookalike"] = lookalike;
    row["reached_on_the_way"] = reached;
    row["route_length_m"] = length;
    row["route_graph_length_m"] = travelled.distance;
    row["route_off_graph_steps"] = travelled.off_graph;
    row["cost_goal"] = made_v->cost_goal;
    // Where a miss comes from: the model read a step of the route as another node than the one
    // the robot met ("model error"), or it foresaw the route right and the program, by the
    // model's own prediction, ends elsewhere than the goal ("cost": the least cost it found
    // did not end at the goal).
    const PredictionCheck check = check_predictions(made_v->predicted, image.size(), n, obs.inputs, images, node_of);
    row["predicted"] = check.predicted;
    row["actual"] = check.actual;
    row["prediction_max_error"] = check.max_error;
    row["predicted_nodes"] = check.predicted_node;
    row["actual_nodes"] = check.actual_node;
    row["first_wrong_step"] = check.first_wrong >= 0 ? json(check.first_wrong) : json(nullptr);
    if (!success) {
      const std::string why = check.max_error.empty() ? "unjudged" : check.first_wrong >= 0 ? "model error" : "cost";
      row["miss"] = why;
      ++misses[why];
    }
    plan_ms.push_back(made_v->plan_ms);
    if (start) {
      if (const auto best = graph::shortest_route(g, *start, goal, graph::RouteMetric::Distance)) {
        // Fig. 11: every distinct program the search found, walked through the true graph.
        json programs = json::array();
        std::vector<std::pair<std::string, double>> found{{made_v->program, made_v->cost}};
        for (size_t a = 0; a < made_v->alternatives.size(); ++a)
          found.emplace_back(made_v->alternatives[a], made_v->alternative_costs[a]);
        for (const auto& [prog, cost] : found) {
          const GraphWalk w = walk(g, *start, prog);
          json path = json::array();
          for (const graph::Point& q : w.path) path.push_back({q.x, q.y});
          programs.push_back({{"program", prog}, {"cost", cost}, {"end_node", w.nodes.back()}, {"distance_m", w.distance},
                              {"verdict", verdict(w, goal, best->distance)}, {"chosen", prog == made_v->program},
                              {"path", path}});
        }
        row["programs_found"] = programs;
        row["shortest_length_m"] = best->distance;
        row["shortest_program"] = graph::program_string(best->program);
        row["program_is_shortest"] = made_v->program == graph::program_string(best->program);
        // Judged on the graph's own metric (graph::travelled_route), where the shortest route
        // is the least: a route with a step the graph does not have (an outcome other than the
        // edge's) has no length on that metric, so it is counted apart and gets no ratio.
        if (success && best->distance > 0) {
          if (travelled.off_graph > 0) {
            ++off_graph_routes;
          } else {
            const double ratio = travelled.distance / best->distance;
            row["optimality_ratio"] = ratio;
            ratios.push_back(ratio);
            if (ratio < 1.0 - 1e-9) ++below_one;
          }
        }
      }
    }
    successes += success ? 1 : 0;
    lookalikes += lookalike ? 1 : 0;
    reached_any += reached ? 1 : 0;
    std::cerr << "  goal " << goal_id << ": node " << goal << ", plan " << made_v->program << " from event " << n
              << (success ? ": arrived" : ": missed (" + row["miss"].get<std::string>() + ")") << (row.contains("optimality_ratio") ? ", ratio " + std::to_string(row["optimality_ratio"].get<double>()) : "")
              << "\n";
    rows.push_back(row);
    // Let the robot wander a few events before the next goal (a new start).
    robot.go_on(3);
  }
  const int given = static_cast<int>(rows.size());
  return json{{"pairs", rows},
              {"goals", given},
              {"redrawn_start_is_goal", redraws},
              {"distinguishable_nodes", distinguishable},
              {"goal_distinct_threshold", o.goal_distinct},
              {"ambiguous_goals", o.ambiguous_goals},
              {"goal_context", o.goal_context},
              {"success_rate", given > 0 ? static_cast<double>(successes) / given : 0.0},
              {"arrived_lookalike", lookalikes},
              {"success_or_lookalike_rate", given > 0 ? static_cast<double>(successes + lookalikes) / given : 0.0},
              {"reached_on_the_way_rate", given > 0 ? static_cast<double>(reached_any) / given : 0.0},
              {"median_optimality_ratio", median(ratios)},
              {"optimality_ratios_below_one", below_one},
              {"routes_off_graph", off_graph_routes},
              {"misses", misses},
              {"inputs", inputs},
              {"median_plan_ms", median(plan_ms)}};
}

// Fig. 11 for the pair whose search found the most distinct programs (a success first).
void plot_fig11(const json& result, const graph::Graph& g, const workspace::Workspace& ws, const fs::path& out) {
  const json* pick = nullptr;
  for (const json& r : result["pairs"]) {
    if (!r.contains("programs_found")) continue;
    auto better = [&](const json& a, const json* b) {
      if (b == nullptr) return true;
      const bool sa = a["success"].get<bool>(), sb = (*b)["success"].get<bool>();
      if (sa != sb) return sa;
      return a["programs_found"].size() > (*b)["programs_found"].size();
    };
    if (better(r, pick)) pick = &r;
  }
  if (pick == nullptr) return;
  const graph::Node& start = g.nodes[static_cast<size_t>((*pick)["start_node"].get<int>())];
  const graph::Node& goal = g.nodes[static_cast<size_t>((*pick)["goal_node"].get<int>())];
  const json data{{"map", workspace::occupancy_json(ws, 0.02)},
                  {"workspace", ws.name},
                  {"goal_id", (*pick)["goal_id"]},
                  {"start", {start.x, start.y}},
                  {"goal", {goal.x, goal.y}},
                  {"programs", (*pick)["programs_found"]}};
  const fs::path file = out / "fig11.json";
  std::ofstream(file) << data.dump() << "\n";
  run_plot("fig11_plot.py", {file.string(), (out / "fig11.png").string()});
}

}  // namespace

std::vector<std::string> planner_args(const PlanOptions& o) {
  return {"--search", o.search, "--replan", o.replan ? "true" : "false", "--cost.tau_max", std::to_string(o.tau_max)};
}

int run_plan(const PlanOptions& o, const PlanExtras& extras) {
  const std::string ws_path = workspace::resolve_workspace(o.learn.workspace, workspace::default_search_dirs()).string();
  const workspace::Workspace ws = workspace::load_workspace(ws_path);
  std::cerr << "plan: probing the true graph of " << ws.name << "\n";
  graph::ProbeConfig probe_cfg = graph::default_probe_config();
  probe_cfg.chain = chain_config_from_sets(o.learn.set);  // the robot the run has (--set)
  const graph::ProbeResult probe = graph::probe(ws.world, ws.name, ws.start, probe_cfg);
  const graph::Reachability reach = graph::reachability(probe.graph, o.tau_max);
  const fs::path out(o.learn.out);
  fs::create_directories(out);
  // The true graph the goals are drawn and judged on, beside the results: for `situated goal
  // --point --graph` and the analysis scripts (tools/analysis), with no probe of their own.
  std::ofstream(out / "graph.json") << graph::graph_file_json(probe.graph, ws_path, probe_cfg).dump() << "\n";
  const int domain = experiment_domain(o.learn.domain);
  dds::Participant participant(static_cast<dds_domainid_t>(domain));
  // Attached, the truth is listened to only once the learning services are there: its
  // /branch_event reader is the one a lock-step branch detector waits for (before_robot).
  TruePoses truth(participant, extras.lockstep, !extras.attach);
  dds::Writer<msgs::Goal> goal_out(participant, dds::ros_topic_name("", msgs::topics::kGoal),
                                   msgs::topics::qos(msgs::topics::kGoal, true));
  dds::Writer<msgs::DetectorGate> gate_out(participant, dds::ros_topic_name("", msgs::topics::kDetectorGate),
                                           msgs::topics::qos(msgs::topics::kDetectorGate, true));
  // The robot wanders freely through the training set and the test travels of the last trial
  // (each at most max_steps + lookahead inputs), and is held at the next event, where the first
  // goal is given.
  const uint32_t held_through = parse_size_list(o.learn.trials, "--trials", 2).back() +
                                static_cast<uint32_t>(o.learn.tests * (o.learn.max_steps + o.learn.lookahead + 1)) + 10;
  learn::Hooks hooks;
  hooks.extra_services.emplace_back("chaotic_planner", planner_args(o));
  hooks.on_services = extras.on_services;
  hooks.truth = &truth;  // pumped with every Observer::pump
  hooks.on_pump = extras.on_pump;
  hooks.attach = extras.attach;
  hooks.before_robot = [&] {
    truth.listen();
    write_gate(gate_out, true, held_through, 0);
  };
  hooks.after_trials = [&](learn::Observer& obs, ServiceSet& services) {
    json r = run_pairs(o, probe.graph, reach, obs, services, truth, goal_out, gate_out, held_through, o.learn.seed);
    if (extras.after_goals) {
      std::cout << planning_line(r) << std::endl;
      std::ofstream(out / "planning.json") << r.dump(1) << "\n";  // completed once the services stop
      extras.after_goals(obs, services);
    }
    return r;
  };
  LearnOptions lo = o.learn;
  json run = learn::run_seed(lo, lo.seed, out, ws_path, participant, domain, hooks);
  json result = run["after"];
  result["workspace"] = ws.name;
  result["seed"] = lo.seed;
  result["search"] = o.search;
  result["replan"] = o.replan;
  result["graph"] = {{"nodes", probe.graph.size()}, {"edges", probe.graph.edges.size()},
                     {"agreement", probe.stats.agreement()}};
  json learned = json::array();
  for (const json& t : run["trials"])
    learned.push_back({{"samples", t["samples"]}, {"mspe", t["mspe"]}, {"avg_steps_to_situate", t["avg_steps_to_situate"]}});
  result["learning"] = learned;
  std::ofstream(out / "planning.json") << result.dump(1) << "\n";
  // The robot's whole travel, for `situated goal --point` and the analysis scripts.
  std::ofstream(out / "sequence.json") << learn::sequence_document(run["sequence"], ws_path, lo.set).dump() << "\n";
  if (o.figures) plot_fig11(result, probe.graph, ws, out);
  std::cout << planning_line(result) << "\n"
            << "wrote " << (out / "planning.json").string() << " and " << (out / "sequence.json").string() << "\n";
  return 0;
}

std::string planning_line(const json& r) {
  return "goals " + r.value("goals", json(0)).dump() + ", success rate " + fixed(number_or_nan(r, "success_rate"), 2) +
         ", median optimality ratio " + fixed(number_or_nan(r, "median_optimality_ratio"), 3) + ", median plan " +
         fixed(number_or_nan(r, "median_plan_ms"), 0) + " ms";
}

void add_experiment_plan_command(CLI::App& experiment) {
  auto o = std::make_shared<PlanOptions>();
  o->learn.trials = "193";
  o->learn.recipe = "improved";
  o->learn.out = "runs/plan";
  CLI::App* c = experiment.add_subcommand(
      "plan", "learn, then K goals from the true graph: situate, plan (chaotic planner), execute; write planning.json");
  c->add_option("--workspace", o->learn.workspace, "workspace name or path")->required();
  c->add_option("--seed", o->learn.seed, "seed of everything random")->capture_default_str();
  c->add_option("--pairs", o->pairs, "goals to give, one after another")->capture_default_str();
  c->add_option("--out", o->learn.out, "output directory")->capture_default_str();
  c->add_option("--trials", o->learn.trials, "learning trials before planning (dataset sizes)")->capture_default_str();
  c->add_option("--tests", o->learn.tests, "test travels per learning trial")->capture_default_str();
  add_recipe_options(*c, o->learn, "training recipe: paper or improved");
  c->add_option("--iterations", o->learn.iterations, "BPTT iterations per training run (paper: 20000)")->capture_default_str();
  c->add_option("--max-runs", o->learn.max_runs, "training runs from fresh weights at most")->capture_default_str();
  c->add_option("--search", o->search, "planner: csd, sd, random, annealing, exhaustive")->capture_default_str();
  c->add_flag("--replan", o->replan, "receding horizon: plan again at every situated event");
  c->add_option("--tau-max", o->tau_max, "longest program (paper: 15)")->capture_default_str();
  c->add_option("--goal-distinct", o->goal_distinct,
                "a goal node's image must differ from every other node's by more than this in some unit")
      ->capture_default_str();
  c->add_flag("--ambiguous-goals,!--distinct-goals", o->ambiguous_goals,
              "goals from the whole graph, also those whose image another node shares (judged by the node; the "
              "default); --distinct-goals: only nodes the robot tells apart");
  c->add_option("--goal-context", o->goal_context,
                "goals that carry the model's context there (planner: cost.goal_context_weight > 0): always, lookalike, never")
      ->check(CLI::IsMember({"lookalike", "always", "never"}))
      ->capture_default_str();
  c->add_option("--set", o->learn.set, "service.param=value for one service (repeatable)");
  c->add_option("--domain", o->learn.domain, "DDS domain (default: one of its own)");
  c->add_option("--timeout", o->learn.timeout, "s of wall time")->capture_default_str();
  c->add_flag("!--no-figures", o->figures, "skip fig11.png (the programs found for one goal, Fig. 11)");
  set_action(*c, [o] {
    apply_recipe(o->learn);
    o->learn.plot = false;
    return run_plan(*o);
  });
}

}  // namespace situated::tools
