#pragma once
// The chaotic planner's decisions (section 4.2 and 5.2), free of DDS: for each branch event
// while a goal is active, what to tell the branch detector. From the situated state (p_n, x_n,
// c_n) the next state (p-hat_{n+1}, c_{n+1}) is computed with eq. (2) and the search of
// situated_plan runs from there, so the program's entries are the decisions x_{n+1}, x_{n+2}, ...
// at the events after n (the robot already took x_n at event n).
//
// Three policies: the paper's (plan once, at the first situated event, and execute the whole
// program), the paper's with plan monitoring (plan again where the input departs from the
// plan's prediction) and receding horizon (plan again at every situated event; the goal is
// reached when the sensory input matches p_d).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "situated/plan/plan.hpp"
#include "situated/rnn/model.hpp"

namespace situated::chaotic_planner {

enum class Search { kCsd, kSd, kRandom, kAnnealing, kExhaustive };
Search parse_search(const std::string& name);  // "csd", "sd", "random", "annealing", "exhaustive"
const char* search_name(Search s);

struct PlannerConfig {
  Search search = Search::kCsd;
  bool replan = false;            // receding horizon: plan again at every situated event (paper: once)
  double goal_tolerance = 0.15;   // per-unit |p - p_d| below which the goal counts as reached (replan)
  // replan: DONE when the sensory input matches the goal (false), or when the latest plan's
  // program has been executed, i.e. where that plan predicts the goal (true): re-planning then
  // only corrects the route on the way, the stopping rule stays the paper's.
  bool replan_done_at_plan_end = false;
  // Plan monitoring (with the paper's plan-once policy): the program is executed, but the input
  // met at each event is compared with the plan's prediction for it; when some unit departs by
  // more than `surprise`, the model was wrong about where the robot is, and the planner plans
  // again from that event (if situated), at most `max_replans` times per goal. The goal is
  // still where the (latest) program ends.
  bool monitor = false;
  double surprise = 0.3;          // per-unit |p - p-hat| above which an event surprises the plan
  int max_replans = 3;            // new plans per goal after the first, at most
  plan::CostConfig cost = plan::cost_config_defaults();
  plan::CsdConfig csd = plan::csd_config_defaults();
  plan::SdConfig sd = plan::sd_config_defaults();
  plan::RandomSearchConfig random = plan::random_search_config_defaults();
  plan::AnnealingConfig annealing = plan::annealing_config_defaults();
  plan::ExhaustiveConfig exhaustive = plan::exhaustive_config_defaults();
  int max_alternatives = 8;       // distinct programs reported beside the chosen one
};
PlannerConfig default_planner_config();
void validate(const PlannerConfig& c);  // throws std::invalid_argument naming the field

enum class Status { kNew, kContinue, kNone, kDone };

struct Alternative {
  std::string program;
  double cost = 0.0;
  int count = 0;
};

struct Decision {
  Status status = Status::kNone;
  std::string why;                       // for the log
  plan::ProgramResult best;              // kNew: the program, its cost terms and prediction
  std::vector<Alternative> alternatives; // kNew: other distinct programs, least cost first
  double plan_ms = 0.0;                  // kNew: wall time of the search
};

// One event as the situator saw it.
struct Observation {
  uint32_t seq = 0;
  bool situated = false;
  Eigen::VectorXd p;        // p_n
  Eigen::VectorXd c;        // c_n
  double x = 0.0;           // x_n, taken at the event
};

class Planner {
 public:
  explicit Planner(const PlannerConfig& cfg);
  void set_model(const rnn::ForwardModel& model);
  bool has_model() const { return model_.has_value(); }
  // A new goal p_d (P units) and, optionally, its context c_d (C units, or empty; used when
  // cost.goal_context_weight > 0): the plan so far is dropped. Throws std::invalid_argument on a
  // bad size or NaN.
  void set_goal(const Eigen::VectorXd& goal, const Eigen::VectorXd& context = Eigen::VectorXd());
  void cancel_goal();
  bool goal_active() const { return goal_.size() > 0 && !done_; }
  // The answer to one event (call only while goal_active()).
  Decision on_event(const Observation& o);

 private:
  Decision plan_from(const Observation& o);
  PlannerConfig cfg_;
  std::optional<rnn::ForwardModel> model_;
  Eigen::VectorXd goal_;
  Eigen::VectorXd goal_context_;  // C or empty
  bool done_ = false;
  int remaining_ = 0;       // entries of the executing program not yet used (paper policy)
  Eigen::MatrixXd expected_;  // monitor: P x (tau + 1), the plan's p-hat at each event after the one it answers
  int step_ = 0;            // monitor: events since the plan was made
  int replans_ = 0;         // monitor: new plans for this goal after its first
  bool planned_ = false;
  uint64_t plans_ = 0;      // searches so far: each uses seed + plans_
};

}  // namespace situated::chaotic_planner
