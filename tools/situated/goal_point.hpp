#pragma once
// `situated goal --point X,Y[,YAW]`: the goal image p_d at a point of the workspace, for
// evaluation. The point is read as a node of the true graph (graph::Graph::locate's
// gates: 0.4 m, 45 degrees), and p_d is the mean sensory input the robot itself met at that node
// in its recorded sequence: the rule `situated experiment plan` gives its goals by. Nothing here
// reaches a service but the p_d it computes. No DDS: tested on its own.
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "situated/graph/graph.hpp"

namespace situated::tools {

// One event of a recorded sequence (learning.json of `situated experiment learn`, sequence.json
// of `situated up`).
struct RecordedEvent {
  uint32_t seq = 0;
  std::vector<double> p;            // the sensory input the robot met there
  std::optional<graph::Pose> pose;  // its true pose (from /ground_truth), when it was recorded
};

// The document's 'sequence'; throws std::invalid_argument naming `where` and the entry when an
// entry is malformed (no seq, p missing, empty, of another size than the first, or not finite;
// a pose without finite x, y, yaw).
std::vector<RecordedEvent> recorded_events(const nlohmann::json& doc, const std::string& where);

// "v1,v2,..." as finite numbers; throws std::invalid_argument naming `option` and the bad value
// (an empty text gives no values).
std::vector<double> parse_numbers(const std::string& text, const std::string& option);

struct PointQuery {
  double x = 0.0, y = 0.0;    // m, world frame
  std::optional<double> yaw;  // rad, the heading of arrival; needed where a place has several
};
// "X,Y" or "X,Y,YAW" (m, m, rad); throws std::invalid_argument naming --point.
PointQuery parse_point(const std::string& text);

struct PointGoal {
  int node = -1;          // the node of the true graph at the point
  std::vector<double> p;  // p_d: mean input of the robot's events located at the node
  int events = 0;         // how many events that mean is over
  double spread = 0.0;    // largest |p_i - mean_i| of one of them, over the units
};

// The node at the query and its image. Without a yaw, the nearest node within the locate radius,
// refused when its place is reached with more than one heading (the message lists them, each
// with its node). Throws std::invalid_argument: no node at the point (the nearest is named), an
// ambiguous heading, or no recorded event at the node.
PointGoal goal_at_point(const graph::Graph& g, const PointQuery& q, const std::vector<RecordedEvent>& events);

}  // namespace situated::tools
