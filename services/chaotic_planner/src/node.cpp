#include "situated/chaotic_planner/node.hpp"

#include <spdlog/spdlog.h>

#include <mutex>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/model.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/subscription.hpp"

namespace situated::chaotic_planner {

NodeConfig default_node_config() {
  // The measured best (docs/DEFAULTS.md, docs/PLANNING.md): CSD long enough to sample about 100
  // programs at the stable phase instead of 6, plan monitoring with up to 6 new plans per goal,
  // and the goal's context weighed beside p_d. The paper's reading: --paper-literal.
  NodeConfig c;
  c.planner.csd.iterations = 40000;
  c.planner.monitor = true;
  c.planner.max_replans = 6;
  c.planner.cost.goal_context_weight = 0.2;
  return c;
}

void declare(service::Params& p, NodeConfig& c) {
  PlannerConfig& k = c.planner;
  p.add("search", &c.search, "csd (eqs. 7-8, the paper), sd (eq. 6), random, annealing, exhaustive");
  p.add("replan", &k.replan, "receding horizon: plan again at every situated event (the paper: plan once)");
  p.add("goal_tolerance", &k.goal_tolerance, "replan: per-unit |p - p_d| below which the goal is reached");
  p.add("monitor", &k.monitor,
        "plan once, but plan again from an event whose input departs from the plan's prediction by more than surprise");
  p.add("surprise", &k.surprise, "monitor: per-unit |p - p-hat| above which an event surprises the plan");
  p.add("max_replans", &k.max_replans, "monitor: new plans per goal after the first, at most");
  p.add("replan_done_at_plan_end", &k.replan_done_at_plan_end,
        "replan: DONE where the latest plan's program ends (false: when p matches the goal)");
  p.add("max_alternatives", &k.max_alternatives, "distinct programs reported beside the chosen one");
  p.add("cost.tau_max", &k.cost.tau_max, "steps of the cascade, the longest program (paper: 15)");
  p.add("cost.distance_unit", &k.cost.distance_unit, "index of the travel distance p^l in p");
  p.add("cost.goal_distance_weight", &k.cost.goal_distance_weight,
        "weight of p^l in E_g (1: eq. (4) as written; 0: the goal recognised by what is seen there)");
  p.add("cost.goal_context_weight", &k.cost.goal_context_weight,
        "weight of the squared distance of c_tau from c_d in E_g when the goal carries a context (beyond the paper; 0: p_d alone)");
  p.add("cost.eps", &k.cost.eps, "epsilon of eq. (4), weight of E_g (paper: 1.0)");
  p.add("cost.gamma", &k.cost.gamma, "gamma of eq. (4), weight of E_c (paper: 0.05)");
  p.add("cost.mu", &k.cost.mu, "mu of eq. (4), weight of E_m (paper: 20.0)");
  p.add("cost.temperature", &k.cost.temperature, "T of E_m, steepness of the binarisation (paper: 0.05)");
  p.add("cost.distance", &c.distance, "E_c: squared (paper) or linear");
  p.add("cost.tau_rule", &c.tau_rule, "tau minimises goal_distance (eps E_g + gamma E_c) or full (the paper, with mu E_m)");
  p.add("cost.motor_input", &c.motor_input, "x into the network: clip to [0, 1], squash, or raw (the paper)");
  p.add("csd.iterations", &k.csd.iterations, "CSD iterations per plan (Fig. 10: 2500)");
  p.add("csd.m", &k.csd.m, "inertia m of eq. (8) (paper: 1.0)");
  p.add("csd.d0", &k.csd.d0, "d0 of eq. (8) (paper: 0.1)");
  p.add("csd.d1", &k.csd.d1, "d1 of eq. (8) (paper: -0.11)");
  p.add("csd.d2", &k.csd.d2, "d2 of eq. (8) (paper: 3.8)");
  p.add("csd.omega", &k.csd.omega, "rad per iteration, omega of eq. (8) (paper: 2 pi / 400)");
  p.add("csd.kappa", &k.csd.kappa, "kappa of eq. (7) (paper: 0.001)");
  p.add("csd.seed", &k.csd.seed, "initial motor units of the first plan (plan k uses seed + k)");
  p.add("csd.past_tau", &c.past_tau, "units past tau: binarise, freeze, or none (the paper)");
  p.add("sd.iterations", &k.sd.iterations, "steepest-descent iterations per plan");
  p.add("sd.eta", &k.sd.eta, "eta of eq. (6)");
  p.add("sd.alpha", &k.sd.alpha, "alpha (momentum) of eq. (6)");
  p.add("sd.seed", &k.sd.seed, "initial motor units of the first plan");
  p.add("random.iterations", &k.random.iterations, "random search: programs drawn per plan");
  p.add("random.seed", &k.random.seed, "random search: seed of the first plan");
  p.add("annealing.iterations", &k.annealing.iterations, "simulated annealing: moves per plan");
  p.add("annealing.t_start", &k.annealing.t_start, "simulated annealing: first temperature (cost units)");
  p.add("annealing.t_end", &k.annealing.t_end, "simulated annealing: last temperature (cost units)");
  p.add("annealing.seed", &k.annealing.seed, "simulated annealing: seed of the first plan");
  p.add("exhaustive.max_length", &k.exhaustive.max_length, "exhaustive search: longest program");
}

void validate(NodeConfig& c) {
  PlannerConfig& k = c.planner;
  k.search = parse_search(c.search);
  if (c.distance == "squared") k.cost.distance = plan::DistanceCost::kSquared;
  else if (c.distance == "linear") k.cost.distance = plan::DistanceCost::kLinear;
  else throw std::invalid_argument("cost.distance: '" + c.distance + "' is not squared or linear");
  if (c.tau_rule == "goal_distance") k.cost.tau_rule = plan::TauRule::kGoalAndDistance;
  else if (c.tau_rule == "full") k.cost.tau_rule = plan::TauRule::kFullCost;
  else throw std::invalid_argument("cost.tau_rule: '" + c.tau_rule + "' is not goal_distance or full");
  if (c.motor_input == "clip") k.cost.motor_input = plan::MotorInput::kClip;
  else if (c.motor_input == "squash") k.cost.motor_input = plan::MotorInput::kSquash;
  else if (c.motor_input == "raw") k.cost.motor_input = plan::MotorInput::kRaw;
  else throw std::invalid_argument("cost.motor_input: '" + c.motor_input + "' is not clip, squash or raw");
  if (c.past_tau == "binarise") k.csd.past_tau = k.sd.past_tau = plan::PastTau::kBinarise;
  else if (c.past_tau == "freeze") k.csd.past_tau = k.sd.past_tau = plan::PastTau::kFreeze;
  else if (c.past_tau == "none") k.csd.past_tau = k.sd.past_tau = plan::PastTau::kNoForce;
  else throw std::invalid_argument("csd.past_tau: '" + c.past_tau + "' is not binarise, freeze or none");
  chaotic_planner::validate(k);
}

namespace {
Eigen::VectorXd to_vector(const dds_sequence_float& s) {
  Eigen::VectorXd v(s._length);
  for (uint32_t i = 0; i < s._length; ++i) v[i] = s._buffer[i];
  return v;
}
uint8_t wire_status(Status s) {
  switch (s) {
    case Status::kNew: return msgs::plan_status::kNew;
    case Status::kContinue: return msgs::plan_status::kContinue;
    case Status::kNone: return msgs::plan_status::kNone;
    case Status::kDone: return msgs::plan_status::kDone;
  }
  return msgs::plan_status::kNone;
}
}  // namespace

int run(service::Context& ctx, const NodeConfig& cfg) {
  namespace t = msgs::topics;
  const bool ls = ctx.lockstep;
  dds::Writer<msgs::Plan> out(ctx.participant, ctx.topic(t::kPlan), t::qos(t::kPlan, ls));
  std::mutex mu;
  Planner planner(cfg.planner);
  uint32_t model_version = 0, goal_id = 0, plan_id = 0;
  uint64_t plans = 0;

  auto publish = [&](uint32_t seq, const Decision& d) {
    msgs::Plan m{};
    m.id = ++plan_id;
    m.status = wire_status(d.status);
    m.goal_id = goal_id;
    m.model_version = model_version;
    m.situation_seq = seq;
    std::string name = search_name(cfg.planner.search);
    m.planner = name.data();
    std::vector<uint8_t> program, alts;
    std::vector<float> predicted, goal;
    std::vector<uint32_t> alt_len;
    std::vector<double> alt_cost;
    if (d.status == Status::kNew) {
      for (char ch : d.best.program) program.push_back(ch == '1' ? 1 : 0);
      for (Eigen::Index k = 0; k < d.best.predicted.cols(); ++k)
        for (Eigen::Index i = 0; i < d.best.predicted.rows(); ++i) predicted.push_back(static_cast<float>(d.best.predicted(i, k)));
      m.cost = d.best.terms.total;
      m.cost_goal = d.best.terms.goal;
      m.cost_distance = d.best.terms.distance;
      m.cost_binary = d.best.terms.binarisation;
      m.iterations = static_cast<uint32_t>(d.best.iterations);
      m.plan_ms = d.plan_ms;
      for (const Alternative& a : d.alternatives) {
        for (char ch : a.program) alts.push_back(ch == '1' ? 1 : 0);
        alt_len.push_back(static_cast<uint32_t>(a.program.size()));
        alt_cost.push_back(a.cost);
      }
    }
    msgs::borrow(m.program, program);
    msgs::borrow(m.predicted, predicted);
    msgs::borrow(m.goal, goal);
    msgs::borrow(m.alternatives, alts);
    msgs::borrow(m.alternative_lengths, alt_len);
    msgs::borrow(m.alternative_costs, alt_cost);
    out.write(m);
  };

  service::Subscription<msgs::Model> models(ctx, t::kModel, "a model", mu, [&](const msgs::Model& m) {
    planner.set_model(msgs::forward_model(m));
    model_version = m.version;
    ctx.log->info("model v{}", m.version);
  }, dds::QosProfile::reader_for(t::qos(t::kModel, ls)));
  service::Subscription<msgs::Goal> goals(ctx, t::kGoal, "goal", mu, [&](const msgs::Goal& m) {
    if (!m.active) {
      planner.cancel_goal();
      ctx.log->info("goal {} cancelled", m.id);
      return;
    }
    try {
      planner.set_goal(to_vector(m.p), to_vector(m.context));
    } catch (const std::exception& e) {
      throw service::Dropped(fmt::format("{}: {}", m.id, e.what()));
    }
    goal_id = m.id;
    ctx.log->info("goal {} ({}): planning at the next situated event", m.id, m.source ? m.source : "");
  }, dds::QosProfile::reader_for(t::qos(t::kGoal, ls)));
  service::Subscription<msgs::Situation> sits(ctx, t::kSituation, "situation", mu, [&](const msgs::Situation& m) {
    // Only the events where the robot stopped for an answer: one met before the detector heard
    // of the goal has been passed already.
    if (!planner.goal_active() || !m.awaiting_plan) return;
    Decision d;
    try {
      Observation o{m.seq, m.situated, to_vector(m.p), to_vector(m.context), static_cast<double>(m.decision)};
      if (!o.p.allFinite() || !o.c.allFinite() || m.decision > 1) throw std::invalid_argument("NaN or a bad decision");
      d = planner.on_event(o);
    } catch (const std::exception& e) {
      throw service::Dropped(fmt::format("{}: {}", m.seq, e.what()));
    }
    publish(m.seq, d);
    if (d.status == Status::kNew) {
      ++plans;
      ctx.log->info("event {}: plan {} ({} steps, E {:.4f}: goal {:.4f}, distance {:.4f}) in {:.1f} ms, {} alternatives",
                    m.seq, d.best.program, d.best.tau, d.best.terms.total, d.best.terms.goal, d.best.terms.distance,
                    d.plan_ms, d.alternatives.size());
    } else {
      ctx.log->debug("event {}: {}", m.seq, d.why);
      if (d.status == Status::kDone) ctx.log->info("event {}: goal {} done ({})", m.seq, goal_id, d.why);
    }
  });
  models.start();
  goals.start();
  sits.start();
  ctx.ready(fmt::format("{} + {} + {} -> {} ({})", models.topic_name(), sits.topic_name(), goals.topic_name(),
                        out.topic_name(), cfg.search));
  ctx.wait_for_shutdown();
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("{} plans, {} messages dropped", plans, models.dropped() + goals.dropped() + sits.dropped());
  return 0;
}

}  // namespace situated::chaotic_planner
