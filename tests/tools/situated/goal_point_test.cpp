// situated goal --point: a point of the workspace read as a node of the true graph, and the mean
// input the robot met there (tools/situated/goal_point.hpp).
#include "goal_point.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <numbers>
#include <string>

namespace situated::tools {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

// Place 0 at the origin reached heading east (node 0) and west (node 1); node 2 alone at
// (2, 0) heading north; node 3 at (4, 0), which the robot's sequence never visits.
graph::Graph four_nodes() {
  graph::Graph g;
  g.workspace = "synthetic";
  auto node = [](int id, double x, double y, double heading, int place) {
    graph::Node n;
    n.id = id;
    n.x = x;
    n.y = y;
    n.heading = heading;
    n.place = place;
    return n;
  };
  g.nodes = {node(0, 0, 0, 0, 0), node(1, 0, 0, kPi, 0), node(2, 2, 0, kPi / 2, 1), node(3, 4, 0, 0, 2)};
  g.index();
  return g;
}

RecordedEvent event(uint32_t seq, std::vector<double> p, std::optional<graph::Pose> pose) {
  return RecordedEvent{seq, std::move(p), pose};
}

std::vector<RecordedEvent> travel() {
  return {event(1, {0.2, 0.4}, graph::Pose{2.05, 0.0, 1.6}),   // node 2
          event(2, {0.9, 0.9}, graph::Pose{0.05, 0.0, 0.1}),   // node 0
          event(3, {0.4, 0.8}, graph::Pose{1.95, 0.1, 1.5}),   // node 2
          event(4, {0.0, 0.0}, std::nullopt),                   // no true pose: not counted
          event(5, {0.1, 0.1}, graph::Pose{0.0, 0.02, 3.1})};  // node 1
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GoalPoint, APointAtOneHeadingGivesTheMeanInputOfTheNodesEvents) {
  const PointGoal goal = goal_at_point(four_nodes(), PointQuery{2.1, 0.0, std::nullopt}, travel());
  EXPECT_EQ(goal.node, 2);
  EXPECT_EQ(goal.events, 2);
  ASSERT_EQ(goal.p.size(), 2u);
  EXPECT_NEAR(goal.p[0], 0.3, 1e-12);
  EXPECT_NEAR(goal.p[1], 0.6, 1e-12);
  EXPECT_NEAR(goal.spread, 0.2, 1e-12);
}

TEST(GoalPoint, APlaceReachedWithTwoHeadingsNeedsTheYawAndTheMessageListsThem) {
  const std::string msg = error_of([] { goal_at_point(four_nodes(), PointQuery{0.1, 0.0, std::nullopt}, travel()); });
  EXPECT_NE(msg.find("2 headings"), std::string::npos) << msg;
  EXPECT_NE(msg.find("node 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("node 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("X,Y,YAW"), std::string::npos) << msg;
  const PointGoal west = goal_at_point(four_nodes(), PointQuery{0.1, 0.0, 3.0}, travel());
  EXPECT_EQ(west.node, 1);
  EXPECT_EQ(west.events, 1);
  EXPECT_NEAR(west.p[0], 0.1, 1e-12);
  const PointGoal east = goal_at_point(four_nodes(), PointQuery{0.1, 0.0, -0.2}, travel());
  EXPECT_EQ(east.node, 0);
  EXPECT_NEAR(east.p[1], 0.9, 1e-12);
}

TEST(GoalPoint, NoNodeThereAWrongHeadingAndAnUnvisitedNodeAreRefusedNamingTheNode) {
  const std::string far = error_of([] { goal_at_point(four_nodes(), PointQuery{10.0, 10.0, std::nullopt}, travel()); });
  EXPECT_NE(far.find("no node of the synthetic graph within 0.40 m"), std::string::npos) << far;
  EXPECT_NE(far.find("the nearest is node 3"), std::string::npos) << far;
  // Node 2 is reached heading north: heading east at its position is no node.
  const std::string heading = error_of([] { goal_at_point(four_nodes(), PointQuery{2.0, 0.0, 0.0}, travel()); });
  EXPECT_NE(heading.find("45 deg"), std::string::npos) << heading;
  EXPECT_NE(heading.find("node 2"), std::string::npos) << heading;
  const std::string unvisited = error_of([] { goal_at_point(four_nodes(), PointQuery{4.0, 0.1, std::nullopt}, travel()); });
  EXPECT_NE(unvisited.find("never met node 3"), std::string::npos) << unvisited;
  EXPECT_NE(unvisited.find("4 events with a true pose"), std::string::npos) << unvisited;
  const std::vector<RecordedEvent> blind{event(1, {0.5, 0.5}, std::nullopt)};
  const std::string no_poses = error_of([&] { goal_at_point(four_nodes(), PointQuery{2.0, 0.0, std::nullopt}, blind); });
  EXPECT_NE(no_poses.find("records no true poses"), std::string::npos) << no_poses;
}

TEST(GoalPoint, RecordedEventsAreReadWithTheirPosesAndBadEntriesAreNamed) {
  const json doc = json::parse(R"({"sequence": [
      {"seq": 7, "x": 1, "p": [0.1, 0.2], "pose": {"x": 1.0, "y": 2.0, "yaw": 0.5}},
      {"seq": 8, "x": 0, "p": [0.3, 0.4], "pose": null},
      {"seq": 9, "x": 0, "p": [0.5, 0.6]}]})");
  const std::vector<RecordedEvent> events = recorded_events(doc, "run.json");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].seq, 7u);
  ASSERT_TRUE(events[0].pose.has_value());
  EXPECT_DOUBLE_EQ(events[0].pose->yaw, 0.5);
  EXPECT_FALSE(events[1].pose.has_value());
  EXPECT_FALSE(events[2].pose.has_value());
  EXPECT_DOUBLE_EQ(events[2].p[1], 0.6);

  auto bad = [](const char* text) { return error_of([&] { recorded_events(json::parse(text), "run.json"); }); };
  EXPECT_NE(bad(R"({"events": []})").find("run.json: no 'sequence'"), std::string::npos);
  EXPECT_NE(bad(R"({"sequence": [{"p": [0.1]}]})").find("run.json: sequence[0].seq"), std::string::npos);
  EXPECT_NE(bad(R"({"sequence": [{"seq": 1, "p": [0.1, "nan"]}]})").find("sequence[0].p[1] is not a finite number"),
            std::string::npos);
  EXPECT_NE(bad(R"({"sequence": [{"seq": 1, "p": [0.1, 0.2]}, {"seq": 2, "p": [0.1]}]})").find("sequence[1].p has 1 units"),
            std::string::npos);
  EXPECT_NE(bad(R"({"sequence": [{"seq": 1, "p": [0.1], "pose": {"x": 1, "y": 2}}]})").find("sequence[0].pose.yaw is missing"),
            std::string::npos);
  EXPECT_NE(bad(R"({"sequence": [{"seq": 1, "p": []}]})").find("sequence[0].p is missing or empty"), std::string::npos);
}

TEST(GoalPoint, PointsAreXYOrXYYawAndAnythingElseIsRefused) {
  const PointQuery two = parse_point("1.5,-2");
  EXPECT_DOUBLE_EQ(two.x, 1.5);
  EXPECT_DOUBLE_EQ(two.y, -2.0);
  EXPECT_FALSE(two.yaw.has_value());
  const PointQuery three = parse_point("1,2,0.25");
  ASSERT_TRUE(three.yaw.has_value());
  EXPECT_DOUBLE_EQ(*three.yaw, 0.25);
  for (const char* text : {"1", "1,x", "1,2,3,4", "1,,2", "", "1,inf"})
    EXPECT_NE(error_of([&] { parse_point(text); }).find("--point"), std::string::npos) << text;
  EXPECT_EQ(parse_numbers("0.5,-1e-3,2", "--p"), (std::vector<double>{0.5, -1e-3, 2.0}));
  EXPECT_TRUE(parse_numbers("", "--p").empty());
  EXPECT_NE(error_of([] { parse_numbers("0.5,nan", "--p"); }).find("--p: 'nan' is not a number"), std::string::npos);
}

}  // namespace
}  // namespace situated::tools
