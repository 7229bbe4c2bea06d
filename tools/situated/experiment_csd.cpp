// situated experiment csd: Figs. 10, 12 and 13 of the paper (sections 5.2, 5.3) and a planner
// bake-off, offline on a trained checkpoint (no DDS, no services).
//
// The problem: a situated test travel of the last trial of learning.json gives the start state
// (p_0, c_0) (the situator's state at its first situated event); the goal p_d is the sensory input
// of the event `lead` steps later in the robot's sequence (lead uniform in lead_min..lead_max), so
// the robot's own decisions x_n..x_{n+lead-1} reach it. The planner's x_0 is the decision at the
// start event (the cascade of common/plan from (p_0, c_0)).
#include "experiment_csd.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "command.hpp"
#include "experiment_common.hpp"
#include "plots.hpp"
#include "situated/core/random.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/plan/plan.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double r6(double v) { return std::round(v * 1e6) / 1e6; }

Eigen::VectorXd vec_of(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
  return v;
}

json vec_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(r6(v(i)));
  return a;
}

json terms_json(const plan::CostTerms& t) {
  return {{"E", t.total}, {"E_g", t.goal}, {"E_c", t.distance}, {"E_m", t.binarisation}};
}

json program_json(const plan::ProgramResult& r) {
  return {{"program", r.program}, {"tau", r.tau}, {"cost", r.terms.total}, {"E_g", r.terms.goal},
          {"E_c", r.terms.distance}};
}

struct Travel {
  int episode = 0;
  long situated_seq = 0;
  Eigen::VectorXd p0, c0;
};

struct Event {
  long seq = 0;
  int x = 0;
  Eigen::VectorXd p;
};

struct Source {
  std::vector<Travel> travels;
  std::vector<Event> events;
  std::map<long, size_t> index;  // seq -> events
};

Source read_source(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const json d = json::parse(in);
  if (!d.contains("sequence") || !d.contains("trials") || d["trials"].empty())
    throw std::runtime_error(path + ": no \"sequence\" or no \"trials\" (not a learning.json)");
  Source s;
  for (const json& e : d["sequence"]) {
    s.index[e["seq"].get<long>()] = s.events.size();
    s.events.push_back({e["seq"].get<long>(), e["x"].get<int>(), vec_of(e["p"])});
  }
  for (const json& t : d["trials"].back()["test_travels"]) {
    if (!t.value("situated", false) || !t.contains("p0") || !t.contains("context0") || !t.contains("situated_seq"))
      continue;
    s.travels.push_back({t.value("episode", 0), t["situated_seq"].get<long>(), vec_of(t["p0"]), vec_of(t["context0"])});
  }
  if (s.travels.empty()) throw std::runtime_error(path + ": no situated test travel in the last trial");
  return s;
}

struct Drawn {
  plan::Problem problem;
  size_t travel = 0;
  int episode = 0;
  long start_seq = 0;
  int lead = 0;
  long goal_seq = 0;
  std::string robot_program;  // the decisions the robot took from the start to the goal
};

Drawn draw(const Source& s, Rng& rng, int lead_min, int lead_max) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const size_t t = static_cast<size_t>(rng.below(s.travels.size()));
    const int lead = lead_min + static_cast<int>(rng.below(static_cast<uint64_t>(lead_max - lead_min + 1)));
    const Travel& tr = s.travels[t];
    const auto it = s.index.find(tr.situated_seq);
    if (it == s.index.end()) continue;
    const size_t i = it->second, g = i + static_cast<size_t>(lead);
    if (g >= s.events.size() || s.events[g].seq != tr.situated_seq + lead) continue;
    Drawn d;
    d.problem = {tr.p0, tr.c0, s.events[g].p, Eigen::VectorXd()};
    d.travel = t;
    d.episode = tr.episode;
    d.start_seq = tr.situated_seq;
    d.lead = lead;
    d.goal_seq = s.events[g].seq;
    for (size_t j = i; j < g; ++j) d.robot_program.push_back(s.events[j].x != 0 ? '1' : '0');
    return d;
  }
  throw std::runtime_error("no test travel has an event lead_min..lead_max steps on in the sequence");
}

json drawn_json(const Drawn& d) {
  return {{"travel", d.travel},   {"episode", d.episode},  {"start_seq", d.start_seq}, {"lead", d.lead},
          {"goal_seq", d.goal_seq}, {"robot_program", d.robot_program}, {"p0", vec_json(d.problem.p0)},
          {"c0", vec_json(d.problem.c0)}, {"goal", vec_json(d.problem.goal)}};
}

struct Entry {
  std::string method;
  plan::ProgramResult result;
  bool found = false;
  double ms = 0.0;
};

const std::vector<std::string> kMethods{"csd", "sd", "random", "annealing", "exhaustive"};

// Every planner on one problem; the exhaustive optimum last in the vector, as in kMethods.
std::vector<Entry> bake(plan::CostFunction& cost, uint64_t seed, int iterations) {
  std::vector<Entry> out;
  for (const std::string& m : kMethods) {
    Entry e;
    e.method = m;
    const Clock::time_point t0 = Clock::now();
    if (m == "csd") {
      plan::CsdConfig c = plan::csd_config_defaults();
      c.seed = seed;
      c.iterations = iterations;
      const plan::SearchResult r = plan::run_csd(cost, c);
      e.found = !r.programs.empty();
      if (e.found) e.result = plan::best_program(r);
    } else if (m == "sd") {
      plan::SdConfig c = plan::sd_config_defaults();
      c.seed = seed;
      c.iterations = iterations;
      const plan::SearchResult r = plan::run_sd(cost, c);
      e.found = !r.programs.empty();
      if (e.found) e.result = plan::best_program(r);
    } else if (m == "random") {
      plan::RandomSearchConfig c = plan::random_search_config_defaults();
      c.seed = seed;
      c.iterations = std::max(1, iterations);
      e.result = plan::random_search(cost, c);
      e.found = true;
    } else if (m == "annealing") {
      plan::AnnealingConfig c = plan::annealing_config_defaults();
      c.seed = seed;
      c.iterations = std::max(1, iterations);
      e.result = plan::simulated_annealing(cost, c);
      e.found = true;
    } else {
      plan::ExhaustiveConfig c = plan::exhaustive_config_defaults();
      c.max_length = std::min(c.max_length, cost.tau_max());
      e.result = plan::exhaustive_search(cost, c);
      e.found = true;
    }
    e.ms = ms_since(t0);
    out.push_back(std::move(e));
  }
  return out;
}

constexpr double kTie = 1e-9;  // cost units: a program this close to the optimum's cost is optimal

json bake_json(const std::vector<Entry>& entries) {
  const plan::ProgramResult& opt = entries.back().result;
  json a = json::array();
  for (const Entry& e : entries) {
    json j{{"method", e.method}, {"found", e.found}, {"ms", e.ms}};
    if (e.found) {
      j.update(program_json(e.result));
      j["evaluations"] = e.result.evaluations;
      j["model_steps"] = e.result.model_steps;
      j["equals_optimum"] = e.result.program == opt.program;
      j["optimal_cost"] = e.result.terms.total <= opt.terms.total + kTie;
      j["excess_cost"] = e.result.terms.total - opt.terms.total;
    } else {
      j["equals_optimum"] = false;
      j["optimal_cost"] = false;
    }
    a.push_back(j);
  }
  return a;
}

}  // namespace

int run_csd_experiment(const CsdOptions& o) {
  if (o.iterations < 0 || o.d2_iterations < 1 || o.problems < 0 || o.lead_min < 1 || o.lead_max < o.lead_min)
    throw std::invalid_argument("bad --iterations, --d2-iterations, --problems or --lead-min/--lead-max");
  const model_trainer::Checkpoint ckpt = model_trainer::load_checkpoint(o.checkpoint);
  const rnn::ForwardModel model = model_trainer::model_of(ckpt);
  const Source src = read_source(o.sequence);
  const fs::path out(o.out);
  fs::create_directories(out);

  plan::CostConfig cc = plan::cost_config_defaults();
  if (o.lead_max > cc.tau_max) throw std::invalid_argument("--lead-max exceeds tau_max " + std::to_string(cc.tau_max));
  Rng rng(o.seed);
  const Drawn main_problem = draw(src, rng, o.lead_min, o.lead_max);
  plan::CostFunction cost(model, main_problem.problem, cc);
  const plan::ProgramResult robot = cost.score(main_problem.robot_program);
  plan::ExhaustiveConfig ec = plan::exhaustive_config_defaults();
  ec.max_length = std::min(ec.max_length, cc.tau_max);
  const plan::ProgramResult optimum = plan::exhaustive_search(cost, ec);

  json result{{"checkpoint", o.checkpoint},
              {"sequence", o.sequence},
              {"seed", o.seed},
              {"model", {{"p", ckpt.sizes.p}, {"c", ckpt.sizes.c}, {"hidden", ckpt.sizes.hidden},
                         {"mse_per_output_unit", ckpt.mse_per_output_unit}, {"samples", ckpt.samples}}},
              {"cost_config", {{"tau_max", cc.tau_max}, {"eps", cc.eps}, {"gamma", cc.gamma}, {"mu", cc.mu},
                               {"temperature", cc.temperature}}},
              {"problem", drawn_json(main_problem)},
              {"robot_program", program_json(robot)},
              {"optimum", program_json(optimum)}};
  std::cout << "problem: travel " << main_problem.episode << ", start seq " << main_problem.start_seq << ", goal seq "
            << main_problem.goal_seq << " (" << main_problem.lead << " events on; the robot took "
            << main_problem.robot_program << ", cost " << fixed(robot.terms.total, 4) << "); exhaustive optimum "
            << optimum.program << ", cost " << fixed(optimum.terms.total, 4) << "\n";

  // Fig. 10: one CSD run, every iteration recorded.
  {
    plan::CsdConfig c = plan::csd_config_defaults();
    c.seed = o.seed;
    c.iterations = o.iterations;
    c.record_every = 1;
    const Clock::time_point t0 = Clock::now();
    const plan::SearchResult r = plan::run_csd(cost, c);
    const double ms = ms_since(t0);
    const plan::SearchRecord& rec = r.record;
    json e = json::array(), eg = json::array(), ecj = json::array(), em = json::array(), x = json::array();
    for (const plan::CostTerms& t : rec.terms) {
      e.push_back(r6(t.total));
      eg.push_back(r6(t.goal));
      ecj.push_back(r6(t.distance));
      em.push_back(r6(t.binarisation));
    }
    for (Eigen::Index n = 0; n < rec.x.rows(); ++n) x.push_back(vec_json(rec.x.row(n).transpose()));
    json samples = json::array();
    for (const plan::Sample& s : r.samples)
      samples.push_back({{"iteration", s.iteration}, {"tau", s.tau},
                         {"program", r.programs[static_cast<size_t>(s.program)].result.program},
                         {"cost", r.programs[static_cast<size_t>(s.program)].result.terms.total},
                         {"continuous", terms_json(s.continuous)}});
    json programs = json::array();
    for (const plan::FoundProgram& f : r.programs) {
      json j = program_json(f.result);
      j["count"] = f.count;
      j["first_iteration"] = f.first_iteration;
      j["equals_optimum"] = f.result.program == optimum.program;
      programs.push_back(j);
    }
    result["fig10"] = {{"iterations", r.iterations}, {"d2", c.d2}, {"ms", ms}, {"diverged", r.diverged},
                       {"record", {{"iteration", rec.iteration}, {"tau", rec.tau}, {"E", e}, {"E_g", eg},
                                   {"E_c", ecj}, {"E_m", em}, {"x", x}}},
                       {"samples", samples}, {"programs", programs},
                       {"best", r.best >= 0 ? json(r.programs[static_cast<size_t>(r.best)].result.program) : json(nullptr)}};
    std::cout << "Fig. 10: " << r.iterations << " CSD iterations in " << fixed(ms, 1) << " ms, " << r.samples.size()
              << " samples, " << r.programs.size() << " distinct programs:";
    for (const plan::FoundProgram& f : r.programs)
      std::cout << " " << f.result.program << " (E " << fixed(f.result.terms.total, 4) << ", x" << f.count << ")";
    std::cout << "\n";
  }

  // Figs. 12-13: the d2 study.
  {
    plan::CsdConfig c = plan::csd_config_defaults();
    c.seed = o.seed;
    plan::D2StudyConfig sc = plan::d2_study_config_defaults();
    sc.iterations = o.d2_iterations;
    const Clock::time_point t0 = Clock::now();
    const plan::D2Study st = plan::d2_study(cost, c, sc);
    const double s = ms_since(t0) / 1000.0;
    json runs = json::array();
    std::cout << "d2 study (" << sc.d2_count << " x " << sc.iterations << " iterations) in " << fixed(s, 2)
              << " s; distinct programs per d2:";
    for (const plan::D2Run& run : st.runs) {
      json programs = json::array();
      for (const plan::FoundProgram& f : run.programs) {
        json j = program_json(f.result);
        j["count"] = f.count;
        j["first_iteration"] = f.first_iteration;
        programs.push_back(j);
      }
      const plan::FoundProgram* best = run.best >= 0 ? &run.programs[static_cast<size_t>(run.best)] : nullptr;
      runs.push_back({{"d2", run.d2}, {"samples", run.samples}, {"distinct", run.distinct}, {"diverged", run.diverged},
                      {"programs", programs}, {"sequence", run.sequence},
                      {"best", best ? json(best->result.program) : json(nullptr)},
                      {"best_cost", best ? json(best->result.terms.total) : json(nullptr)},
                      {"found_optimum", best != nullptr && best->result.terms.total <= optimum.terms.total + kTie}});
      std::cout << " " << fixed(run.d2, 1) << ":" << run.distinct;
    }
    std::cout << "\n";
    result["d2_study"] = {{"iterations_per_d2", sc.iterations}, {"iterations", st.iterations}, {"seconds", s},
                          {"runs", runs}};
  }

  // The bake-off: the problem above, then `problems` more drawn the same way.
  {
    const std::vector<Entry> first = bake(cost, o.seed, o.iterations);
    json main_bake = bake_json(first);
    std::map<std::string, std::vector<double>> ms, excess;
    std::map<std::string, int> same, optimal;
    json problems = json::array();
    std::map<std::pair<size_t, int>, int> distinct;
    for (int k = 0; k < o.problems; ++k) {
      const Drawn d = draw(src, rng, o.lead_min, o.lead_max);
      ++distinct[{d.travel, d.lead}];
      plan::CostFunction ck(model, d.problem, cc);
      const std::vector<Entry> es = bake(ck, o.seed + static_cast<uint64_t>(k) + 1, o.iterations);
      const plan::ProgramResult& opt = es.back().result;
      for (const Entry& e : es) {
        ms[e.method].push_back(e.ms);
        if (e.found) excess[e.method].push_back(e.result.terms.total - opt.terms.total);
        same[e.method] += e.found && e.result.program == opt.program ? 1 : 0;
        optimal[e.method] += e.found && e.result.terms.total <= opt.terms.total + kTie ? 1 : 0;
      }
      json pj = drawn_json(d);
      pj["robot"] = program_json(ck.score(d.robot_program));
      pj["bakeoff"] = bake_json(es);
      problems.push_back(pj);
    }
    json summary = json::array();
    for (const std::string& m : kMethods)
      summary.push_back({{"method", m},
                         {"problems", o.problems},
                         {"equals_optimum", same[m]},
                         {"optimal_cost", optimal[m]},
                         {"median_excess_cost", o.problems > 0 ? json(median(excess[m])) : json(nullptr)},
                         {"max_excess_cost", excess[m].empty() ? json(nullptr)
                                                               : json(*std::max_element(excess[m].begin(), excess[m].end()))},
                         {"median_ms", o.problems > 0 ? json(median(ms[m])) : json(nullptr)}});
    result["bakeoff"] = {{"iterations", o.iterations}, {"main", main_bake}, {"problems", problems},
                         {"distinct_problems", distinct.size()}, {"summary", summary}};

    std::cout << "\nBake-off on the problem above (" << o.iterations << " iterations / programs / moves per search):\n\n"
              << "| method | program | tau | cost E | = optimum | wall ms |\n|---|---|---|---|---|---|\n";
    for (const Entry& e : first)
      std::cout << "| " << e.method << " | " << (e.found ? e.result.program : "-") << " | " << e.result.tau << " | "
                << (e.found ? fixed(e.result.terms.total, 4) : "-") << " | "
                << (e.found && e.result.program == first.back().result.program
                        ? "yes"
                        : (e.found && e.result.terms.total <= first.back().result.terms.total + kTie ? "cost tie" : "no"))
                << " | " << fixed(e.ms, 2) << " |\n";
    if (o.problems > 0) {
      std::cout << "\nBake-off on " << o.problems << " problems (" << distinct.size()
                << " distinct start/goal pairs; searches seeded " << o.seed + 1 << ".." << o.seed + static_cast<uint64_t>(o.problems)
                << "):\n\n| method | = optimum program | optimal cost | median excess cost | max excess cost | median wall ms |\n"
                << "|---|---|---|---|---|---|\n";
      for (const std::string& m : kMethods) {
        const double mx = excess[m].empty() ? std::numeric_limits<double>::quiet_NaN()
                                            : *std::max_element(excess[m].begin(), excess[m].end());
        std::cout << "| " << m << " | " << same[m] << "/" << o.problems << " | " << optimal[m] << "/" << o.problems << " | "
                  << fixed(median(excess[m]), 4) << " | " << fixed(mx, 4) << " | " << fixed(median(ms[m]), 2) << " |\n";
      }
    }
  }

  const fs::path json_path = out / "csd.json";
  std::ofstream(json_path) << result.dump() << "\n";
  std::cout << "\nwrote " << json_path.string() << "\n";
  if (o.plot && run_plot("csd_plot.py", {json_path.string(), out.string()}))
    std::cout << "wrote " << (out / "csd_fig10.png").string() << ", " << (out / "fig12_d2.png").string() << ", "
              << (out / "fig13_hist.png").string() << "\n";
  return 0;
}

void add_experiment_csd_command(CLI::App& experiment) {
  auto o = std::make_shared<CsdOptions>();
  CLI::App* c = experiment.add_subcommand(
      "csd", "offline on a checkpoint: the CSD run of Fig. 10, the d2 study of Figs. 12-13 and a planner bake-off; "
             "write csd.json and figures");
  c->add_option("--checkpoint", o->checkpoint, "model.ckpt of a learning run (state/trainer/model.ckpt)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--sequence", o->sequence, "learning.json of the same run (sequence and test travels)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--seed", o->seed, "seed of the problems drawn and of every search")->capture_default_str();
  c->add_option("--iterations", o->iterations, "iterations of the Fig. 10 run and of each bake-off search (paper: 2500)")
      ->capture_default_str();
  c->add_option("--d2-iterations", o->d2_iterations, "CSD iterations per d2 value (paper: 40000)")->capture_default_str();
  c->add_option("--problems", o->problems, "further problems of the bake-off, drawn like the first")->capture_default_str();
  c->add_option("--lead-min", o->lead_min, "the goal is the event lead-min..lead-max steps after the start")
      ->capture_default_str();
  c->add_option("--lead-max", o->lead_max, "see --lead-min")->capture_default_str();
  c->add_flag("!--no-plot", o->plot, "skip the figures");
  set_action(*c, [o] { return run_csd_experiment(*o); });
}

}  // namespace situated::tools
