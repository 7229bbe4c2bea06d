#include "goal_point.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace situated::tools {

namespace {
using nlohmann::json;

std::string num(double v, int digits = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string describe(const graph::Node& n) {
  return "node " + std::to_string(n.id) + " at (" + num(n.x, 2) + ", " + num(n.y, 2) + ") heading " + num(n.heading) +
         " rad (" + num(n.heading * 180.0 / std::numbers::pi, 0) + " deg)";
}

double number(const json& v, const std::string& where) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw std::invalid_argument(where + " is not a finite number");
  return v.get<double>();
}
}  // namespace

std::vector<RecordedEvent> recorded_events(const json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("sequence") || !doc["sequence"].is_array())
    throw std::invalid_argument(where + ": no 'sequence' (a learning.json of situated experiment learn or a sequence.json of situated up)");
  std::vector<RecordedEvent> out;
  for (const json& e : doc["sequence"]) {
    const std::string at = where + ": sequence[" + std::to_string(out.size()) + "]";
    if (!e.is_object() || !e.contains("seq") || !e["seq"].is_number_unsigned())
      throw std::invalid_argument(at + ".seq is missing or not a sequence number");
    RecordedEvent r;
    r.seq = e["seq"].get<uint32_t>();
    if (!e.contains("p") || !e["p"].is_array() || e["p"].empty()) throw std::invalid_argument(at + ".p is missing or empty");
    for (size_t i = 0; i < e["p"].size(); ++i) r.p.push_back(number(e["p"][i], at + ".p[" + std::to_string(i) + "]"));
    if (!out.empty() && r.p.size() != out.front().p.size())
      throw std::invalid_argument(at + ".p has " + std::to_string(r.p.size()) + " units, sequence[0].p " +
                                  std::to_string(out.front().p.size()));
    if (e.contains("pose") && !e["pose"].is_null()) {
      const json& q = e["pose"];
      if (!q.is_object()) throw std::invalid_argument(at + ".pose is not {x, y, yaw}");
      for (const char* k : {"x", "y", "yaw"})
        if (!q.contains(k)) throw std::invalid_argument(at + ".pose." + k + " is missing");
      r.pose = graph::Pose{number(q["x"], at + ".pose.x"), number(q["y"], at + ".pose.y"), number(q["yaw"], at + ".pose.yaw")};
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    size_t used = 0;
    double d = NAN;
    try {
      d = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || !std::isfinite(d))
      throw std::invalid_argument(option + ": '" + part + "' is not a number");
    v.push_back(d);
  }
  return v;
}

PointQuery parse_point(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, "--point");
  if (v.size() != 2 && v.size() != 3)
    throw std::invalid_argument("--point: '" + text + "' has " + std::to_string(v.size()) + " values (give X,Y or X,Y,YAW in m, m, rad)");
  PointQuery q{v[0], v[1], std::nullopt};
  if (v.size() == 3) q.yaw = v[2];
  return q;
}

PointGoal goal_at_point(const graph::Graph& g, const PointQuery& q, const std::vector<RecordedEvent>& events) {
  if (g.nodes.empty()) throw std::invalid_argument("the graph has no nodes");
  const double radius = g.locate_config.radius;
  const std::string where = "(" + num(q.x, 2) + ", " + num(q.y, 2) + (q.yaw ? ", " + num(*q.yaw) : std::string()) + ")";
  auto dist = [&](const graph::Node& n) { return std::hypot(n.x - q.x, n.y - q.y); };
  const graph::Node* nearest = &g.nodes.front();
  for (const graph::Node& n : g.nodes)
    if (dist(n) < dist(*nearest)) nearest = &n;

  PointGoal goal;
  if (q.yaw) {
    const std::optional<int> n = g.locate(graph::Pose{q.x, q.y, *q.yaw});
    if (!n)
      throw std::invalid_argument("no node of the " + g.workspace + " graph within " + num(radius, 2) + " m and " +
                                  num(g.locate_config.heading * 180.0 / std::numbers::pi, 0) + " deg of " + where +
                                  "; the nearest is " + describe(*nearest));
    goal.node = *n;
  } else {
    if (dist(*nearest) >= radius)
      throw std::invalid_argument("no node of the " + g.workspace + " graph within " + num(radius, 2) + " m of " + where +
                                  "; the nearest is " + describe(*nearest));
    // The nodes of the nearest place that are within reach of the point: one per arrival heading.
    std::vector<const graph::Node*> at_place;
    for (const graph::Node& n : g.nodes)
      if (n.place == nearest->place && dist(n) < radius) at_place.push_back(&n);
    if (at_place.size() > 1) {
      std::string list;
      for (const graph::Node* n : at_place) list += (list.empty() ? "" : "; ") + describe(*n);
      throw std::invalid_argument("the robot arrives at " + where + " with " + std::to_string(at_place.size()) +
                                  " headings: " + list + ". Give the heading: --point X,Y,YAW (rad)");
    }
    goal.node = nearest->id;
  }

  // p_d: the mean of the robot's inputs at the node's events (as experiment plan's goals).
  std::vector<const RecordedEvent*> mine;
  int with_pose = 0;
  for (const RecordedEvent& e : events) {
    if (!e.pose) continue;
    ++with_pose;
    if (g.locate(*e.pose) == goal.node) mine.push_back(&e);
  }
  const graph::Node& node = g.nodes.at(static_cast<size_t>(goal.node));
  if (with_pose == 0)
    throw std::invalid_argument("the sequence records no true poses (" + std::to_string(events.size()) +
                                " events): record it again with this version of situated");
  if (mine.empty())
    throw std::invalid_argument("the robot never met " + describe(node) + " in its sequence (" + std::to_string(with_pose) +
                                " events with a true pose): choose a place it travelled");
  goal.p.assign(mine.front()->p.size(), 0.0);
  for (const RecordedEvent* e : mine)
    for (size_t i = 0; i < goal.p.size(); ++i) goal.p[i] += e->p[i] / static_cast<double>(mine.size());
  for (const RecordedEvent* e : mine)
    for (size_t i = 0; i < goal.p.size(); ++i) goal.spread = std::max(goal.spread, std::abs(e->p[i] - goal.p[i]));
  goal.events = static_cast<int>(mine.size());
  return goal;
}

}  // namespace situated::tools
