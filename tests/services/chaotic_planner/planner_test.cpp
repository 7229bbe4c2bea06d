// The chaotic planner's decisions per event: the paper's policy (plan once at the first
// situated event, then continue until the program is executed) and receding horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "situated/chaotic_planner/planner.hpp"
#include "situated/rnn/model.hpp"

namespace cp = situated::chaotic_planner;
namespace rnn = situated::rnn;

namespace {
cp::Observation obs(uint32_t seq, bool situated, double pv = 0.5) {
  return {seq, situated, Eigen::VectorXd::Constant(5, pv), Eigen::VectorXd::Constant(4, 0.5), 1.0};
}
cp::PlannerConfig fast(cp::Search s) {
  cp::PlannerConfig c = cp::default_planner_config();
  c.search = s;
  c.csd.iterations = 800;
  c.exhaustive.max_length = 6;
  c.cost.tau_max = 6;
  return c;
}
}  // namespace

TEST(ChaoticPlannerPolicy, PaperPlansOnceThenExecutesToTheEnd) {
  cp::Planner pl(fast(cp::Search::kCsd));
  EXPECT_EQ(pl.on_event(obs(0, true)).status, cp::Status::kNone) << "no goal";
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.3));
  EXPECT_EQ(pl.on_event(obs(1, true)).status, cp::Status::kNone) << "no model yet";
  pl.set_model(rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5));
  EXPECT_EQ(pl.on_event(obs(2, false)).status, cp::Status::kNone) << "not situated";
  const cp::Decision d = pl.on_event(obs(3, true));
  ASSERT_EQ(d.status, cp::Status::kNew);
  ASSERT_GE(d.best.tau, 1);
  ASSERT_LE(d.best.tau, 6);
  EXPECT_EQ(static_cast<int>(d.best.program.size()), d.best.tau);
  EXPECT_EQ(d.best.predicted.cols(), d.best.tau);
  EXPECT_GT(d.plan_ms, 0.0);
  // Events 4 .. 3 + tau take the program's decisions; the goal is event 4 + tau.
  for (int k = 0; k < d.best.tau; ++k) EXPECT_EQ(pl.on_event(obs(4 + k, k % 2 == 0)).status, cp::Status::kContinue);
  EXPECT_EQ(pl.on_event(obs(4 + d.best.tau, true)).status, cp::Status::kDone);
  EXPECT_FALSE(pl.goal_active());
}

TEST(ChaoticPlannerPolicy, RecedingHorizonReplansAndStopsAtTheGoalImage) {
  cp::PlannerConfig c = fast(cp::Search::kExhaustive);
  c.replan = true;
  cp::Planner pl(c);
  pl.set_model(rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5));
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.2));
  EXPECT_EQ(pl.on_event(obs(0, true, 0.8)).status, cp::Status::kNew);
  EXPECT_EQ(pl.on_event(obs(1, false, 0.8)).status, cp::Status::kContinue) << "lost: keep executing";
  EXPECT_EQ(pl.on_event(obs(2, true, 0.8)).status, cp::Status::kNew) << "plans again";
  EXPECT_EQ(pl.on_event(obs(3, true, 0.25)).status, cp::Status::kDone) << "within 0.15 of p_d";
}

TEST(ChaoticPlannerPolicy, RecedingHorizonCanStopWhereTheLatestPlanEnds) {
  cp::PlannerConfig c = fast(cp::Search::kExhaustive);
  c.replan = true;
  c.replan_done_at_plan_end = true;
  cp::Planner pl(c);
  pl.set_model(rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5));
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.2));
  const cp::Decision first = pl.on_event(obs(0, true, 0.8));
  ASSERT_EQ(first.status, cp::Status::kNew);
  // Not situated: the plan goes on and its count runs down; a matching p does not stop it.
  int tau = first.best.tau;
  uint32_t seq = 1;
  if (tau > 1) {
    EXPECT_EQ(pl.on_event(obs(seq++, false, 0.2)).status, cp::Status::kContinue);
    --tau;
  }
  // Situated again: a new plan from here, whose own end is the goal.
  const cp::Decision again = pl.on_event(obs(seq++, true, 0.8));
  ASSERT_EQ(again.status, cp::Status::kNew);
  for (int k = 0; k < again.best.tau; ++k) EXPECT_EQ(pl.on_event(obs(seq++, false, 0.8)).status, cp::Status::kContinue);
  EXPECT_EQ(pl.on_event(obs(seq++, true, 0.8)).status, cp::Status::kDone);
  EXPECT_FALSE(pl.goal_active());
}

TEST(ChaoticPlannerPolicy, MonitorKeepsAPlanWhoseEventsComeAsPredicted) {
  cp::PlannerConfig c = fast(cp::Search::kExhaustive);
  c.monitor = true;
  c.surprise = 1e-9;  // only the predicted input itself, at its own event, is no surprise
  cp::Planner pl(c);
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5);
  pl.set_model(model);
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.2));
  const cp::Observation start = obs(0, true, 0.8);
  const cp::Decision d = pl.on_event(start);
  ASSERT_EQ(d.status, cp::Status::kNew);
  // The events come exactly as the plan predicted them: p-hat_1 from eq. (2), then the cascade.
  const Eigen::VectorXd first = rnn::step(model, start.p, start.x, start.c).p;
  cp::Observation o = obs(1, true);
  o.p = first;
  EXPECT_EQ(pl.on_event(o).status, cp::Status::kContinue);
  for (int k = 0; k < d.best.tau - 1; ++k) {
    o.seq = static_cast<uint32_t>(2 + k);
    o.p = d.best.predicted.col(k);
    EXPECT_EQ(pl.on_event(o).status, cp::Status::kContinue) << "step " << k;
  }
  o.seq = static_cast<uint32_t>(1 + d.best.tau);
  o.p = d.best.predicted.col(d.best.tau - 1);
  EXPECT_EQ(pl.on_event(o).status, cp::Status::kDone) << "the goal is where the program ends";
}

TEST(ChaoticPlannerPolicy, MonitorPlansAgainWhereTheInputDepartsFromThePrediction) {
  cp::PlannerConfig c = fast(cp::Search::kExhaustive);
  c.monitor = true;
  c.surprise = 0.3;
  c.max_replans = 1;
  cp::Planner pl(c);
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5);
  pl.set_model(model);
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.2));
  const cp::Observation start = obs(0, true, 0.8);
  ASSERT_EQ(pl.on_event(start).status, cp::Status::kNew);
  // An input far from p-hat_1 in every unit (>= 0.5 away).
  const Eigen::VectorXd first = rnn::step(model, start.p, start.x, start.c).p;
  cp::Observation o = obs(1, false);
  for (Eigen::Index i = 0; i < o.p.size(); ++i) o.p(i) = first(i) > 0.5 ? 0.0 : 1.0;
  EXPECT_EQ(pl.on_event(o).status, cp::Status::kContinue) << "not situated: nothing to plan from";
  o.seq = 2;
  o.situated = true;
  o.p = Eigen::VectorXd::Constant(5, 2.0);  // departs from any p-hat in (0, 1) by more than 1
  const cp::Decision again = pl.on_event(o);
  ASSERT_EQ(again.status, cp::Status::kNew) << again.why;
  EXPECT_NE(again.why.find("planned again"), std::string::npos) << again.why;
  // The replan budget is spent: a surprise now is executed through, to the new program's end.
  uint32_t seq = 3;
  for (int k = 0; k < again.best.tau; ++k) {
    o.seq = seq++;
    EXPECT_EQ(pl.on_event(o).status, cp::Status::kContinue) << "step " << k;
  }
  o.seq = seq;
  EXPECT_EQ(pl.on_event(o).status, cp::Status::kDone);
  // A new goal has its own budget.
  pl.set_goal(Eigen::VectorXd::Constant(5, 0.3));
  ASSERT_EQ(pl.on_event(obs(10, true, 0.8)).status, cp::Status::kNew);
  o.seq = 11;
  EXPECT_EQ(pl.on_event(o).status, cp::Status::kNew) << "planned again for the new goal";
}

TEST(ChaoticPlannerPolicy, MonitorAndRecedingHorizonAreRefusedTogether) {
  cp::PlannerConfig c = fast(cp::Search::kCsd);
  c.monitor = true;
  c.replan = true;
  EXPECT_THROW(cp::Planner{c}, std::invalid_argument);
  c.replan = false;
  c.surprise = 0.0;
  EXPECT_THROW(cp::Planner{c}, std::invalid_argument);
}

TEST(ChaoticPlannerPolicy, SameInputsSamePlanAndEverySearchWorks) {
  const rnn::ForwardModel m = rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 9);
  for (cp::Search s : {cp::Search::kCsd, cp::Search::kSd, cp::Search::kRandom, cp::Search::kAnnealing, cp::Search::kExhaustive}) {
    std::string program;
    for (int rep = 0; rep < 2; ++rep) {
      cp::Planner pl(fast(s));
      pl.set_model(m);
      pl.set_goal(Eigen::VectorXd::Constant(5, 0.7));
      const cp::Decision d = pl.on_event(obs(0, true));
      ASSERT_EQ(d.status, cp::Status::kNew) << cp::search_name(s);
      if (rep == 0) program = d.best.program;
      else EXPECT_EQ(d.best.program, program) << cp::search_name(s) << ": seeded, deterministic";
    }
  }
}

TEST(ChaoticPlannerPolicy, BadInputIsRefusedWithItsName) {
  cp::Planner pl(fast(cp::Search::kCsd));
  pl.set_model(rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 5));
  try {
    pl.set_goal(Eigen::VectorXd::Constant(3, 0.5));
    FAIL() << "a goal of 3 units was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal"), std::string::npos) << e.what();
  }
  Eigen::VectorXd g = Eigen::VectorXd::Constant(5, 0.5);
  g[2] = std::nan("");
  EXPECT_THROW(pl.set_goal(g), std::invalid_argument);
  EXPECT_THROW(cp::parse_search("nope"), std::invalid_argument);
  cp::PlannerConfig c = cp::default_planner_config();
  c.goal_tolerance = 0.0;
  EXPECT_THROW(cp::Planner{c}, std::invalid_argument);
}

// Beyond the paper: a goal may carry the context c_d the model is in there. Its size is checked,
// and with a large cost.goal_context_weight the plan ends where the model's context is c_d
// rather than where p-hat is p_d.
TEST(ChaoticPlannerPolicy, AGoalContextIsCheckedAndSteersThePlan) {
  const rnn::ForwardModel model = rnn::ForwardModel::random(rnn::sizes_defaults(), 2.0, 9);
  const cp::Observation o = obs(0, true);
  // (p-hat, c) at the end of a program, as the planner's cascade runs it from o
  auto end_of = [&](const std::string& program) {
    rnn::StepOutput s = rnn::step(model, o.p, o.x, o.c);
    for (char ch : program) s = rnn::step(model, s.p, ch == '1' ? 1.0 : 0.0, s.c);
    return s;
  };
  const rnn::StepOutput a = end_of("1011");
  const rnn::StepOutput b = end_of("0110");
  ASSERT_GT((a.c - b.c).squaredNorm(), 0.01);  // the contexts differ: the test can tell them apart

  cp::PlannerConfig c = fast(cp::Search::kExhaustive);
  c.cost.gamma = 0.0;
  cp::Planner by_image(c);
  by_image.set_model(model);
  by_image.set_goal(a.p, b.c);  // weight 0 (the paper): the context is carried, not used
  const cp::Decision da = by_image.on_event(o);
  ASSERT_EQ(da.status, cp::Status::kNew);
  EXPECT_LT(da.best.terms.goal, 1e-9) << da.best.program;  // p-hat = p_d exactly (program 1011)

  c.cost.goal_context_weight = 1000.0;
  cp::Planner by_context(c);
  by_context.set_model(model);
  by_context.set_goal(a.p, b.c);
  const cp::Decision db = by_context.on_event(o);
  ASSERT_EQ(db.status, cp::Status::kNew);
  const rnn::StepOutput chosen = end_of(db.best.program);
  // E_g of 0110 is 1/2 |p_b - p_a|^2 <= 2.5, so the chosen program's context is within
  // sqrt(2.5 / 500) of c_d; 1011's is not.
  EXPECT_LE((chosen.c - b.c).squaredNorm(), 2.5 / 500.0 + 1e-12) << db.best.program;
  EXPECT_NE(db.best.program, "1011");

  EXPECT_THROW(by_context.set_goal(a.p, Eigen::VectorXd::Constant(3, 0.5)), std::invalid_argument);
  Eigen::VectorXd bad = b.c;
  bad[0] = std::nan("");
  EXPECT_THROW(by_context.set_goal(a.p, bad), std::invalid_argument);
}
