#pragma once
// situated experiment plan: the learning protocol, then K goals taken from the true graph of
// the workspace (situated map graph), each given to the chaotic planner as the sensory image
// the robot met at that node; the robot stops at the next situated event, plans, executes the
// program, and the true graph judges the route. Writes DIR/planning.json.
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <string>
#include <vector>

#include "experiment_learn.hpp"

namespace CLI { class App; }

namespace situated::tools {

struct PlanOptions {
  LearnOptions learn;            // the learning run first (trials default "193", recipe improved)
  int pairs = 10;                // goals, one after another
  std::string search = "csd";    // the planner's search
  bool replan = false;           // receding horizon instead of the paper's plan-once
  int tau_max = 15;              // longest program (paper: 15)
  double goal_distinct = 0.15;   // a goal's image differs from every other node's by more than this in
                                 // some unit (the situator's threshold: what the robot tells apart)
  bool ambiguous_goals = true;   // goals from the whole graph, also those that look like another node (judged by the node)
  // Which goals carry the newest model's context there (used by the planner only with
  // chaotic_planner.cost.goal_context_weight > 0): "always", "lookalike" (goals another node
  // looks like) or "never".
  std::string goal_context = "always";
  bool figures = true;           // fig11.png: the programs found for one goal through the true graph
};

class ServiceSet;
namespace learn { class Observer; }

// What `situated up` and `situated scenario` add to the planning run: supervision, status and
// serving goals after it.
struct PlanExtras {
  std::function<void(ServiceSet&)> on_services;                 // before the services start
  std::function<void()> on_pump;                                // after every pump of the observer
  std::function<void(learn::Observer&, ServiceSet&)> after_goals;  // after the K goals, services still up
  bool attach = false;    // drive the services running on the domain (start none, keep their state)
  bool lockstep = true;   // their clock (a started set always runs lock-step)
};

int run_plan(const PlanOptions& o, const PlanExtras& extras = {});
// "goals 3, success rate 0.67, median optimality ratio 1.000, median plan 312 ms" from a
// planning.json (its numbers to the precision they have).
std::string planning_line(const nlohmann::json& planning);
// The chaotic planner's parameters in a planning run (started with the learning services).
std::vector<std::string> planner_args(const PlanOptions& o);
void add_experiment_plan_command(CLI::App& experiment);

}  // namespace situated::tools
