#include "situated/chaotic_planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace situated::chaotic_planner {

Search parse_search(const std::string& name) {
  if (name == "csd") return Search::kCsd;
  if (name == "sd") return Search::kSd;
  if (name == "random") return Search::kRandom;
  if (name == "annealing") return Search::kAnnealing;
  if (name == "exhaustive") return Search::kExhaustive;
  throw std::invalid_argument("planner: unknown search '" + name + "' (csd, sd, random, annealing, exhaustive)");
}

const char* search_name(Search s) {
  switch (s) {
    case Search::kCsd: return "csd";
    case Search::kSd: return "sd";
    case Search::kRandom: return "random";
    case Search::kAnnealing: return "annealing";
    case Search::kExhaustive: return "exhaustive";
  }
  return "?";
}

PlannerConfig default_planner_config() { return PlannerConfig{}; }

void validate(const PlannerConfig& c) {
  plan::validate(c.cost);
  plan::validate(c.csd);
  plan::validate(c.sd);
  plan::validate(c.random);
  plan::validate(c.annealing);
  plan::validate(c.exhaustive);
  if (!(c.goal_tolerance > 0.0)) throw std::invalid_argument("goal_tolerance must be > 0");
  if (c.max_alternatives < 0) throw std::invalid_argument("max_alternatives must be >= 0");
  if (!(c.surprise > 0.0)) throw std::invalid_argument("surprise must be > 0");
  if (c.max_replans < 0) throw std::invalid_argument("max_replans must be >= 0");
  if (c.monitor && c.replan) throw std::invalid_argument("monitor and replan are two policies: choose one");
}

Planner::Planner(const PlannerConfig& cfg) : cfg_(cfg) { validate(cfg_); }

void Planner::set_model(const rnn::ForwardModel& model) {
  if (model.sizes().p <= cfg_.cost.distance_unit)
    throw std::invalid_argument("planner: the model has " + std::to_string(model.sizes().p) +
                                " sensory units, cost.distance_unit is " + std::to_string(cfg_.cost.distance_unit));
  model_.emplace(model);
  planned_ = false;  // a program of the old model is not trusted any more
  remaining_ = 0;
}

void Planner::set_goal(const Eigen::VectorXd& goal, const Eigen::VectorXd& context) {
  if (model_ && goal.size() != model_->sizes().p)
    throw std::invalid_argument("goal: " + std::to_string(goal.size()) + " units, the model has " +
                                std::to_string(model_->sizes().p));
  if (goal.size() == 0 || !goal.allFinite()) throw std::invalid_argument("goal: empty, NaN or infinite");
  if (model_ && context.size() != 0 && context.size() != model_->sizes().c)
    throw std::invalid_argument("goal context: " + std::to_string(context.size()) + " units, the model has " +
                                std::to_string(model_->sizes().c));
  if (!context.allFinite()) throw std::invalid_argument("goal context: NaN or infinite");
  goal_ = goal;
  goal_context_ = context;
  done_ = false;
  planned_ = false;
  remaining_ = 0;
  replans_ = 0;
}

void Planner::cancel_goal() {
  goal_.resize(0);
  goal_context_.resize(0);
  done_ = false;
  planned_ = false;
  remaining_ = 0;
}

Decision Planner::on_event(const Observation& o) {
  Decision d;
  if (!goal_active()) {
    d.why = "no goal";
    return d;
  }
  if (!model_) {
    d.why = "no model yet";
    return d;
  }
  // The paper: the program, once made, is executed to its end; the goal is where it ends.
  if (!cfg_.replan && planned_) {
    // Plan monitoring: this event's input against the plan's prediction for it.
    if (cfg_.monitor && step_ < expected_.cols()) {
      const double miss = (o.p - expected_.col(step_)).cwiseAbs().maxCoeff();
      ++step_;
      if (miss > cfg_.surprise && o.situated && replans_ < cfg_.max_replans) {
        ++replans_;
        Decision again = plan_from(o);
        again.why = "planned again: the input departs from the plan's prediction by " + std::to_string(miss);
        return again;
      }
    }
    if (--remaining_ <= 0) {
      done_ = true;
      d.status = Status::kDone;
      d.why = "the program has been executed";
    } else {
      d.status = Status::kContinue;
      d.why = std::to_string(remaining_) + " events to go";
    }
    return d;
  }
  // Receding horizon, stopping where the latest plan ends.
  if (cfg_.replan && cfg_.replan_done_at_plan_end && planned_ && --remaining_ <= 0) {
    done_ = true;
    d.status = Status::kDone;
    d.why = "the latest program has been executed";
    return d;
  }
  if (!o.situated) {
    d.status = planned_ ? Status::kContinue : Status::kNone;
    d.why = "not situated";
    return d;
  }
  if (cfg_.replan && !cfg_.replan_done_at_plan_end && (o.p - goal_).cwiseAbs().maxCoeff() < cfg_.goal_tolerance) {
    done_ = true;
    d.status = Status::kDone;
    d.why = "the sensory input matches the goal";
    return d;
  }
  return plan_from(o);
}

Decision Planner::plan_from(const Observation& o) {
  const rnn::ForwardModel& model = *model_;
  if (o.p.size() != model.sizes().p || o.c.size() != model.sizes().c)
    throw std::invalid_argument("planner: observation sizes do not fit the model");
  // eq. (2): the state at the next event, where the program's first decision is taken.
  const rnn::StepOutput next = rnn::step(model, o.p, o.x, o.c);
  // A goal context of another model's size (a model of other sizes came after the goal) is left out.
  const bool context_fits = goal_context_.size() == model.sizes().c;
  plan::Problem problem{next.p, next.c, goal_, context_fits ? goal_context_ : Eigen::VectorXd()};
  plan::CostFunction cost(model, problem, cfg_.cost);
  const auto t0 = std::chrono::steady_clock::now();
  Decision d;
  const uint64_t seed_shift = plans_++;
  switch (cfg_.search) {
    case Search::kCsd:
    case Search::kSd: {
      plan::SearchResult r;
      if (cfg_.search == Search::kCsd) {
        plan::CsdConfig c = cfg_.csd;
        c.seed += seed_shift;
        r = plan::run_csd(cost, c);
      } else {
        plan::SdConfig c = cfg_.sd;
        c.seed += seed_shift;
        r = plan::run_sd(cost, c);
      }
      d.best = plan::best_program(r);
      std::vector<const plan::FoundProgram*> others;
      for (const plan::FoundProgram& f : r.programs)
        if (f.result.program != d.best.program) others.push_back(&f);
      std::sort(others.begin(), others.end(), [](const auto* a, const auto* b) {
        return a->result.terms.total < b->result.terms.total;
      });
      for (size_t i = 0; i < others.size() && static_cast<int>(i) < cfg_.max_alternatives; ++i)
        d.alternatives.push_back({others[i]->result.program, others[i]->result.terms.total, others[i]->count});
      break;
    }
    case Search::kRandom: {
      plan::RandomSearchConfig c = cfg_.random;
      c.seed += seed_shift;
      d.best = plan::random_search(cost, c);
      break;
    }
    case Search::kAnnealing: {
      plan::AnnealingConfig c = cfg_.annealing;
      c.seed += seed_shift;
      d.best = plan::simulated_annealing(cost, c);
      break;
    }
    case Search::kExhaustive:
      d.best = plan::exhaustive_search(cost, cfg_.exhaustive);
      break;
  }
  d.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  d.status = Status::kNew;
  d.why = "planned";
  planned_ = true;
  remaining_ = d.best.tau + 1;  // the goal is the event after the program's last decision
  // What the plan expects at the events n+1 .. n+1+tau: p-hat_{n+1}, then the cascade's.
  expected_.resize(next.p.size(), d.best.predicted.cols() + 1);
  expected_.col(0) = next.p;
  expected_.rightCols(d.best.predicted.cols()) = d.best.predicted;
  step_ = 0;
  return d;
}

}  // namespace situated::chaotic_planner
