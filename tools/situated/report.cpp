#include "report.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "command.hpp"
#include "experiment_common.hpp"
#include "plots.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/launch/process.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What the step's runner leaves beside the result: the command, its wall time and exit code.
constexpr const char* kStepRecord = "report-step.json";
// How often a running step is checked for a stop request.
constexpr std::chrono::milliseconds kPollInterval{200};
// A learned model's files inside a learning run's directory.
const fs::path kCheckpoint = fs::path("state") / "trainer" / "model.ckpt";

// The sub-folder of one seed, as the experiments' --seeds write them, and a step run once per seed.
std::string seed_dir(uint64_t seed) { return "seed-" + std::to_string(seed); }
std::string seeded(const std::string& prefix, uint64_t seed) { return prefix + "/" + seed_dir(seed); }
uint64_t first_seed(const std::string& seeds) { return parse_seed_range(seeds).front(); }

std::optional<json> load_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    std::cerr << "report: " << file.string() << " is not valid JSON; its step counts as not run\n";
    return std::nullopt;
  }
  return j;
}

// The options, separated by spaces.
std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::string command_line(const std::vector<std::string>& args) { return "situated " + joined(args); }

// The options of a step's command that shape its result: without the places it reads and writes
// and the DDS domain (--out, --checkpoint, --sequence, --domain and their values), so that runs
// moved to another directory, or run on another domain, are still the same step's.
std::vector<std::string> result_options(const std::vector<std::string>& args) {
  static const std::set<std::string> kPlaces{"--out", "--checkpoint", "--sequence", "--domain"};
  std::vector<std::string> r;
  for (size_t i = 0; i < args.size(); ++i) {
    if (kPlaces.count(args[i])) {
      ++i;  // and its value
      continue;
    }
    r.push_back(args[i]);
  }
  return r;
}
// The same of a recorded step: its "args", or, in a record written before they were kept, its
// command split at spaces (without the leading "situated").
std::vector<std::string> recorded_options(const json& rec) {
  std::vector<std::string> args;
  if (rec.contains("args") && rec["args"].is_array()) {
    for (const json& a : rec["args"])
      if (a.is_string()) args.push_back(a.get<std::string>());
  } else if (rec.contains("command") && rec["command"].is_string()) {
    std::stringstream in(rec["command"].get<std::string>());
    for (std::string word; in >> word;) args.push_back(word);
    if (!args.empty()) args.erase(args.begin());
  }
  return result_options(args);
}

// median [min, max] (n) of the finite values of v, with `digits` digits.
struct Spread {
  std::vector<double> v;
  void add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  std::string str(int digits) const {
    if (v.empty()) return "-";
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (v.size() == 1) return fixed(v.front(), digits);
    return fixed(median(v), digits) + " [" + fixed(*lo, digits) + ", " + fixed(*hi, digits) + "]";
  }
  double med() const { return median(v); }
};

// The paper's results (sections 5.1-5.3 and 6), one run each.
// Table 1: kPaperTable1 (experiment_common.hpp).
constexpr double kPaperFig6GoodShare = 0.70;  // "more than 70 percent" of unit errors below 0.1
constexpr double kPaperFig8AfterRemoval = 2.0;  // branches from the obstacle's removal to correct predictions
constexpr double kFig8MetWithin = kPaperFig8AfterRemoval + 2.0;  // median events to recovery that still count as met
constexpr double kFig6GoodError = 0.1;        // the paper's "good" prediction
constexpr double kGoodLookaheadMspe = 0.01;   // a test travel whose 7-step lookahead we call accurate
constexpr double kTargetSuccess = 0.9;         // our planning target: share of goals reached
constexpr double kTargetRatio = 1.1;           // and the median optimality ratio at most
constexpr int kPaperFig10Programs = 4;        // 101, 01010, 110, 00 in 2,500 iterations
constexpr double kFig13D2[] = {2.2, 3.8, 5.0};

// The planners of the planning study: each a step per seed, plan-<name>/seed-S.
struct PlannerVariant {
  const char* name;
  const char* label;
  std::vector<std::string> args;  // of `situated experiment plan`
};
const PlannerVariant kPlanners[] = {
    {"csd", "chaotic steepest descent, the default: 40,000 iterations, plan monitoring, the goal's context (beyond the paper)",
     {"--search", "csd"}},
    {"csd-paper", "chaotic steepest descent as in the paper: 2,500 iterations, plan once, p_d alone",
     {"--search", "csd", "--goal-context", "never", "--set", "chaotic_planner.csd.iterations=2500", "--set",
      "chaotic_planner.monitor=false", "--set", "chaotic_planner.cost.goal_context_weight=0"}},
    {"sd", "steepest descent with momentum, 40,000 iterations, the default policy",
     {"--search", "sd", "--set", "chaotic_planner.sd.iterations=40000"}},
    {"random", "random search over binary programs, the default policy", {"--search", "random"}},
    {"annealing", "simulated annealing, the default policy", {"--search", "annealing"}},
    {"exhaustive", "exhaustive search through the model, the default policy", {"--search", "exhaustive"}},
};
#ifdef NDEBUG
constexpr const char* kBuild = "optimised";
#else
constexpr const char* kBuild = "debug (assertions on)";
#endif

// The planners of o.planners, in the order of kPlanners; throws std::invalid_argument naming an unknown one.
std::vector<const PlannerVariant*> chosen_planners(const ReportOptions& o) {
  std::set<std::string> names;
  std::stringstream in(o.planners);
  for (std::string name; std::getline(in, name, ',');) {
    const bool known = std::any_of(std::begin(kPlanners), std::end(kPlanners), [&](const PlannerVariant& v) { return name == v.name; });
    if (!known) {
      std::string all;
      for (const PlannerVariant& v : kPlanners) all += std::string(all.empty() ? "" : ", ") + v.name;
      throw std::invalid_argument("--planners: unknown planner '" + name + "' (" + all + ")");
    }
    names.insert(name);
  }
  std::vector<const PlannerVariant*> r;
  for (const PlannerVariant& v : kPlanners)
    if (names.count(v.name)) r.push_back(&v);
  if (r.empty() || names.count("csd") == 0) throw std::invalid_argument("--planners: csd (the default) must be among them");
  return r;
}

class Report {
 public:
  Report(const ReportOptions& o, fs::path runs, const std::vector<ReportStep>& steps, fs::path out)
      : o_(o), runs_(std::move(runs)), out_(std::move(out)), steps_(steps) {
    fs::create_directories(out_ / "figures");
    load_final_trials();
  }

  std::string markdown() {
    header();
    fig3();
    table1();
    fig6_fig7();
    fig8();
    fig10();
    fig11_planning();
    fig12_fig13();
    fig15();
    bakeoff();
    std::ostringstream all;
    all << head_.str() << "\n## Summary\n\n" << summary_.str() << "\n" << body_.str();
    all << "\n## Steps\n\n| step | directory | state | wall s |\n|---|---|---|---|\n";
    for (const ReportStep& s : steps_) {
      const std::optional<json>& rec = file(fs::path(s.dir) / kStepRecord);
      const bool done = fs::exists(fs::path(s.dir) / s.result);
      all << "| " << s.name << " | `" << s.dir << "` | " << (done ? (rec ? "run by the report" : "collected") : "not run") << " | "
          << (rec ? fixed(number_or_nan(*rec, "seconds"), 0) : "-") << " |\n";
    }
    return all.str();
  }

 private:
  const ReportStep* step(const std::string& name) const {
    const auto it = std::find_if(steps_.begin(), steps_.end(), [&](const ReportStep& s) { return s.name == name; });
    return it == steps_.end() ? nullptr : &*it;
  }
  // A result file, read once however many sections use it.
  const std::optional<json>& file(const fs::path& path) {
    const auto it = files_.find(path);
    return it != files_.end() ? it->second : files_.emplace(path, load_json(path)).first->second;
  }
  const std::optional<json>& result(const std::string& name) {
    static const std::optional<json> kNone;
    const ReportStep* s = step(name);
    return s ? file(fs::path(s->dir) / s->result) : kNone;
  }
  // The command of step `name`; for a step run once per seed (<prefix>/seed-S), the others differ
  // only in the seed.
  void command(const std::string& name) {
    const ReportStep* s = step(name);
    if (!s) return;
    if (name.find("/seed-") != std::string::npos)
      body_ << "\nOne run per seed; for seed " << name.substr(name.rfind('-') + 1) << ":\n";
    // What ran, when the report ran it; else the command that makes it.
    const std::optional<json>& rec = file(fs::path(s->dir) / kStepRecord);
    const std::string ran = rec && (*rec)["command"].is_string() ? (*rec)["command"].get<std::string>() : command_line(s->args);
    body_ << "\n```\n" << ran << "\n```\n";
  }
  void missing(const std::string& name) { body_ << "\n*Not run yet* (step `" << name << "`): run `situated report` again.\n"; }
  // Copies runs/<from> to figures/<to> and links it; says so when the figure is missing.
  void figure(const fs::path& from, const std::string& to, const std::string& caption) {
    std::error_code ec;
    if (!fs::exists(from)) {
      body_ << "\n*(figure " << from.filename().string() << " was not drawn)*\n";
      return;
    }
    fs::copy_file(from, out_ / "figures" / to, fs::copy_options::overwrite_existing, ec);
    if (ec) {
      body_ << "\n*(figure " << to << " not copied: " << ec.message() << ")*\n";
      return;
    }
    body_ << "\n![" << caption << "](figures/" << to << ")\n";
  }
  void claim(const std::string& what, const std::string& paper, const std::string& ours, const std::string& verdict) {
    summary_ << "| " << what << " | " << paper << " | " << ours << " | " << verdict << " |\n";
  }

  std::string sets() const {
    std::string r;
    for (const std::string& entry : o_.set) r += " --set " + entry;
    return r;
  }
  void header() {
    head_ << "# Reproduction report: " << o_.workspace << "\n\n"
          << "Each result of Tani's paper (sections 5.1-5.3 and 6; the paper reports one run of each) beside ours, "
             "measured over seeds: cells are median [min, max] over the seeds named in each section. "
             "Made by\n\n```\n"
          << "situated report --workspace " << o_.workspace << " --out " << out_.string() << " --runs " << runs_.string()
          << " --tests " << o_.tests << " --iterations " << o_.iterations << " --max-runs " << o_.max_runs << " --planners " << o_.planners << " --learn-seeds " << o_.learn_seeds << " --plan-seeds " << o_.plan_seeds << " --recovery-seeds "
          << o_.recovery_seeds << " --attractor-seeds " << o_.attractor_seeds << " --trials " << o_.trials << " --pairs "
          << o_.pairs << " --disturbances " << o_.disturbances << " --d2-iterations " << o_.d2_iterations
          << " --attractor-steps " << o_.attractor_steps << sets() << "\n```\n\n"
          << "which runs every experiment below (or collects it from `" << runs_.string()
          << "` when it has already run) and rewrites this page. Single-run figures (Figs. 6, 7, 10, 12, 13, 15) use the "
             "model of learning seed "
          << figure_seed_ << " of the improved recipe, the seed whose final-trial MSPE is the sweep's median. "
          << "Machine: " << std::thread::hardware_concurrency() << " hardware threads, " << kBuild << " build.\n";
    summary_ << "| result | paper (one run) | ours | |\n|---|---|---|---|\n";
  }

  // The results of the steps <prefix>/seed-S for the seeds of `seeds` that have one.
  std::vector<std::pair<uint64_t, const json*>> per_seed(const std::string& prefix, const std::string& seeds) {
    std::vector<std::pair<uint64_t, const json*>> r;
    for (uint64_t seed : parse_seed_range(seeds))
      if (const std::optional<json>& j = result(seeded(prefix, seed))) r.emplace_back(seed, &*j);
    return r;
  }

  void fig3() {
    body_ << "\n## Fig. 3: a travel and its sensory flow\n\n"
          << "Paper: an example of the robot's travel under random branching, and the sensory flow along it.\n";
    const auto runs = per_seed("wander", o_.learn_seeds);
    const uint64_t first = first_seed(o_.learn_seeds);
    if (runs.empty()) return missing(seeded("wander", first));
    Spread branches, terminals, path, sim;
    int collisions = 0;
    for (const auto& [seed, run] : runs) {
      const json& w = *run;
      branches.add(number_or_nan(w, "branch_events"));
      terminals.add(number_or_nan(w, "terminal_events"));
      path.add(number_or_nan(w, "path_m"));
      sim.add(number_or_nan(w, "sim_seconds"));
      collisions += w.value("collisions", 0);
    }
    body_ << "\nOurs (seeds " << o_.learn_seeds << ", " << runs.size() << " runs of " << (*runs.front().second)["events"] << " events): " << branches.str(0)
          << " branches and " << terminals.str(0) << " terminal points, " << path.str(1) << " m travelled in " << sim.str(0)
          << " s simulated; " << collisions << " collisions in all. The figure: seed " << first << ".\n";
    claim("Fig. 3: travel under random branching, no collisions", "one travel", std::to_string(runs.size()) + " seeds, " +
          std::to_string(collisions) + " collisions", collisions == 0 ? "met" : "not met");
    command(seeded("wander", first));
    figure(fs::path(step(seeded("wander", first))->dir) / "trajectory.png", "fig3_trajectory.png", "Fig. 3: travel and sensory flow");
  }

  void table1() {
    body_ << "\n## Table 1: learning trials\n\n"
          << "The protocol of section 5.1: wander, retrain from random weights at each dataset size, then 10 test travels "
             "from arbitrary starts (open loop until situated, then a 7-step closed-loop lookahead on a random motor "
             "program, executed and compared). MSPE = mean square prediction error per sensory unit. Baselines measured on "
             "the same tests: predicting the training mean, and a memoryless predictor (docs/LEARNING.md).\n";
    for (const std::string recipe : {"paper", "improved"}) {
      const std::string name = "learn-" + recipe;
      body_ << "\n### " << (recipe == "paper" ? "The paper's recipe" : "Improved recipe (warm-up closed loop, stride 2, Adam)")
            << "\n";
      const std::optional<json>& s = result(name);
      if (!s) {
        missing(name);
        continue;
      }
      body_ << "\nSeeds " << (*s)["seeds"].get<std::string>() << " (" << (*s)["failed_seeds"] << " failed).\n\n"
            << "| trial | samples | iterations | steps to situate | MSPE | MSPE, mean baseline | MSPE, memoryless | "
               "tests never situated | paper: samples / iterations / steps / MSPE |\n|---|---|---|---|---|---|---|---|---|\n";
      for (const json& row : (*s)["table"]) {
        const auto cell = [&](const char* key, int digits) {
          if (!row.contains(key)) return std::string("-");
          const json& c = row[key];
          return fixed(number_or_nan(c, "median"), digits) + " [" + fixed(number_or_nan(c, "min"), digits) + ", " + fixed(number_or_nan(c, "max"), digits) + "]";
        };
        const int trial = row["trial"].get<int>();
        body_ << "| " << trial << " | " << fixed(number_or_nan(row["samples"], "median"), 0) << " | " << cell("iterations", 0) << " | "
              << cell("avg_steps_to_situate", 1) << " | " << cell("mspe", 4) << " | " << cell("mspe_mean_baseline", 4) << " | "
              << cell("mspe_memoryless", 4) << " | ";
        // MSPE and steps are over the tests that situated; those that never did are counted here.
        if (row.contains("never_situated"))
          body_ << row["never_situated"]["tests"].get<int>() << " of " << row["never_situated"]["of"].get<int>();
        else
          body_ << "-";
        body_ << " | ";
        if (trial >= 1 && trial <= 3) {
          const PaperTrial& p = kPaperTable1[trial - 1];
          body_ << p.samples << " / " << p.iterations << " / " << p.steps << " / " << p.mspe;
        }
        body_ << " |\n";
      }
      const json& last = (*s)["table"].back();
      const double mspe = number_or_nan(last["mspe"], "median"), steps = number_or_nan(last["avg_steps_to_situate"], "median");
      const PaperTrial& p3 = kPaperTable1[2];
      const bool met = mspe <= p3.mspe && steps <= p3.steps;
      claim("Table 1, final trial (" + recipe + " recipe): MSPE, steps to situate", fixed(p3.mspe, 3) + ", " + fixed(p3.steps, 1),
            fixed(mspe, 4) + ", " + fixed(steps, 1) + " (median of " + fixed(number_or_nan(last["mspe"], "n"), 0) + " seeds)",
            met ? "met" : "not met");
      command(name);
    }
    figure(runs_ / "table1.png", "table1.png", "Table 1: MSPE and steps to situate against samples, both recipes, beside the paper");
  }

  // The final trial of each seed of the improved sweep, read once: Figs. 6 and 7, and the figure
  // seed, the seed whose final-trial MSPE is the sweep's median (the lower of the middle two)
  // among those with a model, so that the single-run figures show a typical model (the first
  // learning seed while the sweep has not run).
  void load_final_trials() {
    figure_seed_ = first_seed(o_.learn_seeds);
    const ReportStep* sweep = step("learn-improved");
    if (!sweep) return;
    std::vector<std::pair<double, uint64_t>> by_mspe;
    for (uint64_t seed : parse_seed_range(o_.learn_seeds)) {
      const fs::path dir = fs::path(sweep->dir) / seed_dir(seed);
      const std::optional<json> l = load_json(dir / "learning.json");
      if (!l || !l->contains("trials") || (*l)["trials"].empty()) continue;
      final_trials_.emplace_back(seed, (*l)["trials"].back());
      const double mspe = number_or_nan(final_trials_.back().second, "mspe");
      if (std::isfinite(mspe) && fs::exists(dir / kCheckpoint)) by_mspe.emplace_back(mspe, seed);
    }
    if (by_mspe.empty()) return;
    std::sort(by_mspe.begin(), by_mspe.end());
    figure_seed_ = by_mspe[(by_mspe.size() - 1) / 2].second;
  }

  void fig6_fig7() {
    body_ << "\n## Figs. 6 and 7: prediction error and lookahead\n\n"
          << "Paper (final trial): more than 70% of the unit prediction errors below 0.1 (Fig. 6); a lookahead for the program "
             "1100111 that \"agrees very well\" with the sensory sequence the robot then met (Fig. 7).\n";
    const auto& trials = final_trials_;
    if (trials.empty()) return missing("learn-improved");
    Spread good, accurate;
    for (const auto& [seed, t] : trials) {
      double below = 0, all = 0, travels = 0, ok = 0;
      for (const json& tr : t["test_travels"]) {
        if (!tr.value("situated", false)) continue;
        ++travels;
        if (number_or_nan(tr, "mspe") < kGoodLookaheadMspe) ++ok;
        const json& a = tr["actual"];
        const json& p = tr["predicted"];
        for (size_t i = 0; i < std::min(a.size(), p.size()); ++i)
          for (size_t u = 0; u < std::min(a[i].size(), p[i].size()); ++u) {
            ++all;
            if (std::abs(a[i][u].get<double>() - p[i][u].get<double>()) < kFig6GoodError) ++below;
          }
      }
      if (all > 0) good.add(below / all);
      if (travels > 0) accurate.add(ok / travels);
    }
    body_ << "\nOurs (improved recipe, final trial, seeds " << o_.learn_seeds << ", " << trials.size() << " runs): share of unit errors below 0.1 "
          << good.str(3) << "; share of situated test travels whose 7-step lookahead MSPE is below " << kGoodLookaheadMspe << ": "
          << accurate.str(2) << ".\n";
    claim("Fig. 6: unit lookahead errors below 0.1", "> 0.70", good.str(3), good.med() > kPaperFig6GoodShare ? "met" : "not met");
    claim("Fig. 7: situated test travels with an accurate 7-step lookahead (MSPE < 0.01)", "\"agrees very well\" (one travel)",
          accurate.str(2), "measured");
    command("learn-improved");
    const fs::path run = fs::path(step("learn-improved")->dir) / seed_dir(figure_seed_);
    figure(run / "fig6_error_histogram.png", "fig6_error_histogram.png", "Fig. 6: lookahead error histogram");
    figure(run / "fig7b_lookahead.png", "fig7b_lookahead.png", "Fig. 7 b: lookahead against actual");
  }

  void fig8() {
    body_ << "\n## Fig. 8: recovery from a temporary obstacle\n\n"
          << "Paper (one travel): predictions wrong from the 2nd branch after the obstacle was placed; obstacle removed at the "
             "4th; correct again after the 6th, i.e. 2 branches after removal.\n";
    const ReportStep* s = step("recovery");
    if (!s || !fs::exists(fs::path(s->dir) / s->result)) return missing("recovery");
    int placed = 0, lost = 0, recovered = 0;
    Spread after, correct, lost_steps;
    for (uint64_t seed : parse_seed_range(o_.recovery_seeds)) {
      const std::optional<json>& r = file(fs::path(s->dir) / seed_dir(seed) / "recovery.json");
      if (!r) continue;
      for (const json& d : (*r)["disturbances"]) {
        if (!d.value("placed", false)) continue;
        ++placed;
        if (d.value("lost", false)) ++lost;
        if (d.value("recovered", false)) {
          ++recovered;
          after.add(number_or_nan(d, "steps_to_recover_after_removal"));
          correct.add(number_or_nan(d, "steps_to_correct_after_removal"));
        }
        lost_steps.add(number_or_nan(d, "steps_lost"));
      }
    }
    body_ << "\nOurs (seeds " << o_.recovery_seeds << ", " << placed << " disturbances): situatedness lost in " << lost << ", regained in "
          << recovered << "; events from the removal to the prediction correct again (every unit within the situator's threshold, "
          << "from there on until situated) " << correct.str(1) << ", to situated again (the situator's rule, twice in a row) "
          << after.str(1) << "; events without situatedness " << lost_steps.str(1) << ".\n";
    // Met when every lost disturbance recovered, the prediction correct again within a few
    // branches of the paper's 2 (median): the paper reads Fig. 8 b's predictions, not a flag.
    const bool all_back = lost > 0 && recovered == lost;
    const bool soon = !correct.v.empty() && correct.med() <= kFig8MetWithin;
    claim("Fig. 8: prediction correct again within " + fixed(kFig8MetWithin, 0) + " events of the obstacle's removal (median)",
          "yes, 2 branches after removal (one travel)",
          std::to_string(recovered) + " of " + std::to_string(lost) + " lost; correct again " + correct.str(1) +
              " events after removal, situated again " + after.str(1),
          all_back && soon ? "met" : recovered > 0 ? "partly" : "not met");
    command("recovery");
    figure(fs::path(s->dir) / seed_dir(first_seed(o_.recovery_seeds)) / "recovery_fig8.png",
           "fig8_recovery.png", "Fig. 8 b: actual against predicted per branch step, one seed");
  }

  void fig10() {
    body_ << "\n## Fig. 10: one chaotic search\n\n"
          << "Paper: 2,500 CSD iterations from A to the dead end B; " << kPaperFig10Programs
          << " distinct motor programs at the stable phase (101, 01010, 110, 00).\n";
    const auto runs = per_seed("csd", o_.learn_seeds);
    const std::optional<json>& c = result(seeded("csd", figure_seed_));
    if (runs.empty() || !c) return missing(seeded("csd", figure_seed_));
    Spread distinct, ms;
    int best_is_optimum = 0;
    for (const auto& [seed, run] : runs) {
      const json& r = *run;
      distinct.add(static_cast<double>(r["fig10"]["programs"].size()));
      ms.add(number_or_nan(r["fig10"], "ms"));
      best_is_optimum += r["fig10"]["best"] == r["optimum"]["program"] ? 1 : 0;
    }
    const json& f = (*c)["fig10"];
    body_ << "\nOurs (the learned model of each of seeds " << o_.learn_seeds << ", " << runs.size() << " models; a start and a goal 2-5 events later from its test "
          << "travels): " << distinct.str(1) << " distinct programs at the stable phase in " << f["iterations"]
          << " iterations; the best equals the model's optimum (exhaustive search through the model) in " << best_is_optimum << " of "
          << runs.size() << "; " << ms.str(1) << " ms per run. The figure (seed " << figure_seed_ << "): " << f["programs"].size()
          << " programs, best " << f["best"].get<std::string>() << ", optimum " << (*c)["optimum"]["program"].get<std::string>() << ".\n";
    claim("Fig. 10: distinct programs in 2,500 CSD iterations", std::to_string(kPaperFig10Programs), distinct.str(1),
          distinct.med() > 1 ? "shown" : "not shown");
    command(seeded("csd", figure_seed_));
    figure(fs::path(step(seeded("csd", figure_seed_))->dir) / "csd_fig10.png", "fig10_csd.png",
           "Fig. 10: cost history and motor program raster");
  }

  void fig11_planning() {
    body_ << "\n## Fig. 11 and planning success\n\n"
          << "Paper (one goal): of the 4 programs found, 2 nearly optimal, 1 redundant, 1 to a wrong goal whose sensory image "
             "resembled the goal's. No success rate is given; our target: 90% of goals with median optimality ratio "
             "<= 1.1.\n";
    body_ << "\nOurs: for each of seeds " << o_.plan_seeds << ", learn (improved recipe, " << parse_size_list(o_.trials, "--trials", 2).back() << " samples), then "
          << o_.pairs
          << " goals drawn from the whole true graph (a goal that looks like another node carries the model's context "
             "there); plan from the situated state, execute, judge by the true graph (arriving at a lookalike of the "
             "goal is a miss). Every distinct program the planner found for a goal is walked through the true graph (optimal / "
             "redundant / wrong goal). A miss is a model error when a predicted step of the chosen program is nearest to the "
             "image of another node than the one the robot met there, else a cost miss (the model foresaw the route and "
             "that it ends elsewhere: the least cost found was not at the goal).\n\n"
          << "The optimality ratio is the route's length on the true graph's own edges over the shortest route's "
             "(graph::travelled_route), so it cannot be below 1; a route that reached the goal with a step the graph "
             "does not have (an outcome other than the edge's) has no length on that metric and is counted apart, "
             "without a ratio.\n\n"
          << "| search | seeds | success rate | median optimality ratio | ratios below 1 / routes with a step off the graph (no ratio) | "
             "median plan ms | programs found per goal | optimal / redundant / wrong goal | misses: model error / cost "
             "|\n|---|---|---|---|---|---|---|---|---|\n";
    bool any = false;
    for (const PlannerVariant* variant : chosen_planners(o_)) {
      const PlannerVariant& planner = *variant;
      const std::string search = planner.name;
      Spread success, ratio, ms, found;
      std::map<std::string, int> verdicts, misses;
      const auto runs = per_seed("plan-" + search, o_.plan_seeds);
      const size_t seeds = runs.size();
      bool judged = false;  // runs older than the miss classification have none
      int below_one = 0, off_graph = 0;
      for (const auto& [seed, p] : runs) {
        below_one += p->value("optimality_ratios_below_one", 0);
        off_graph += p->value("routes_off_graph", 0);
        success.add(number_or_nan(*p, "success_rate"));
        ratio.add(number_or_nan(*p, "median_optimality_ratio"));
        ms.add(number_or_nan(*p, "median_plan_ms"));
        if (p->contains("misses")) {
          judged = true;
          for (const auto& [why, count] : (*p)["misses"].items()) misses[why] += count.get<int>();
        }
        for (const json& pair : (*p)["pairs"]) {
          if (!pair.contains("programs_found")) continue;
          found.add(static_cast<double>(pair["programs_found"].size()));
          for (const json& f : pair["programs_found"]) ++verdicts[f.value("verdict", "?")];
        }
      }
      if (seeds == 0) continue;
      any = true;
      body_ << "| " << planner.label << " | " << seeds << " | "
            << success.str(2) << " | " << ratio.str(3) << " | " << below_one << " / " << off_graph << " | " << ms.str(1) << " | "
            << found.str(1) << " | " << verdicts["optimal"]
            << " / " << verdicts["redundant"] << " / " << verdicts["wrong goal"] << " | "
            << (judged ? std::to_string(misses["model error"]) + " / " + std::to_string(misses["cost"]) : "-") << " |\n";
      // The planning target: at least 0.9 of the goals with a median optimality ratio of at most 1.1.
      const std::string reached = success.str(2) + ", ratio " + fixed(ratio.med(), 3);
      const char* target = success.med() >= kTargetSuccess && ratio.med() <= kTargetRatio ? "met" : "not met";
      if (search == "csd") {
        claim("Fig. 11: distinct programs found per goal (optimal / redundant / wrong goal)", "4 (2 / 1 / 1), one goal",
              found.str(1) + " (" + std::to_string(verdicts["optimal"]) + " / " + std::to_string(verdicts["redundant"]) + " / " +
                  std::to_string(verdicts["wrong goal"]) + " over all goals)",
              "measured");
        claim("Planning: goals reached by the default planner, CSD (target: >= 0.9, ratio <= 1.1)", "not given", reached,
              target);
      } else if (search == "sd") {
        claim("Planning: goals reached by steepest descent alone (paper: trapped in local minima)", "not measured",
              success.str(2), "measured");
      } else if (search == "csd-paper") {
        claim("Planning: goals reached by the paper's plan-once CSD of 2,500 iterations", "-", reached, target);
      } else if (search == "exhaustive") {
        claim("Planning: goals reached by exhaustive search through the same model", "-", success.str(2), "measured");
      }
    }
    const std::string first = seeded("plan-csd", first_seed(o_.plan_seeds));
    if (!any) return missing(first);
    command(first);
    body_ << "(one run per seed and planner; the others with their options instead of `--search csd`";
    const char* sep = ": ";
    for (const PlannerVariant* v : chosen_planners(o_))
      if (std::string(v->name) != "csd") body_ << std::exchange(sep, "; ") << v->name << " `" << joined(v->args) << "`";
    body_ << ")\n";
    if (const ReportStep* s = step(first))
      figure(fs::path(s->dir) / "fig11.png", "fig11_programs.png", "Fig. 11: the programs found for one goal, walked through the true graph");
  }

  void fig12_fig13() {
    body_ << "\n## Figs. 12 and 13: the d2 study\n\n"
          << "Paper: d2 from 2.2 to 5.4 in steps of 0.4, 40,000 iterations each, 100 samples at the stable phase: the number of "
             "distinct programs falls as d2 grows (one program at 5.4); small d2 spreads the costs widely and changes program "
             "almost every cycle, large d2 gives near-optimal costs and repeats programs, trapped for long periods.\n";
    const auto runs = per_seed("csd", o_.learn_seeds);
    if (runs.empty()) return missing(seeded("csd", figure_seed_));
    // Per d2 (in the order of the study), over the models.
    std::map<double, Spread> distinct, cost, repeat;
    std::map<double, int> optimum;
    Spread seconds;
    for (const auto& [seed, run] : runs) {
      const json& c = *run;
      seconds.add(number_or_nan(c["d2_study"], "seconds"));
      for (const json& r : c["d2_study"]["runs"]) {
        const double d2 = std::round(number_or_nan(r, "d2") * 10.0) / 10.0;
        std::vector<double> costs;
        int most = 0;
        for (const json& p : r["programs"]) {
          for (int i = 0; i < p["count"].get<int>(); ++i) costs.push_back(number_or_nan(p, "cost"));
          most = std::max(most, p["count"].get<int>());
        }
        distinct[d2].add(number_or_nan(r, "distinct"));
        cost[d2].add(median(costs));
        repeat[d2].add(most);
        optimum[d2] += r.value("found_optimum", false) ? 1 : 0;
      }
    }
    body_ << "\nOurs (the problem of Fig. 10 on the model of each of seeds " << o_.learn_seeds << ", " << runs.size() << " models):\n\n| d2 | distinct programs | median "
             "sampled cost | largest repeat count | models whose search finds their optimum |\n|---|---|---|---|---|\n";
    int rises = 0;
    double previous = -1.0;
    for (const auto& [d2, s] : distinct) {
      body_ << "| " << fixed(d2, 1) << " | " << s.str(0) << " | " << cost[d2].str(4) << " | " << repeat[d2].str(0) << " | " << optimum[d2]
            << " of " << runs.size() << " |\n";
      if (previous >= 0.0 && s.med() > previous) ++rises;
      previous = s.med();
    }
    const double bottom = distinct.begin()->second.med(), top = distinct.rbegin()->second.med();
    claim("Fig. 12: distinct programs at the smallest and largest d2 (medians)", "falls with d2; 1 at 5.4",
          fixed(bottom, 0) + " -> " + fixed(top, 0) + " (" + std::to_string(rises) + " rise(s) on the way)",
          top < bottom ? (top <= 1.0 && rises == 0 ? "met" : "trend") : "not met");
    body_ << "\nThe whole study took " << seconds.str(2) << " s per model (" << (*runs.front().second)["d2_study"]["iterations"]
          << " iterations). Figs. 12 and 13 (seed " << figure_seed_ << ") show d2 = " << fixed(kFig13D2[0], 1) << ", "
          << fixed(kFig13D2[1], 1) << ", " << fixed(kFig13D2[2], 1) << " for Fig. 13.\n";
    command(seeded("csd", figure_seed_));
    figure(fs::path(step(seeded("csd", figure_seed_))->dir) / "fig12_d2.png", "fig12_d2.png", "Fig. 12: distinct programs against d2");
    figure(fs::path(step(seeded("csd", figure_seed_))->dir) / "fig13_hist.png", "fig13_hist.png", "Fig. 13: cost and repeat histograms");
  }

  void fig15() {
    body_ << "\n## Fig. 15: the global attractor\n\n"
          << "Paper: closed-loop forward computation under a random motor program for 2,000 steps, first 100 dropped; the "
             "orbits of two context units from several initial contexts all reach the same invariant set, with a highly "
             "one-dimensional structure.\n";
    int runs = 0, same = 0;
    Spread dim, ratio, real;
    for (const auto& [seed, a] : per_seed("attractor", o_.attractor_seeds)) {
      ++runs;
      if ((*a)["between"].value("same_invariant_set", false)) ++same;
      dim.add(number_or_nan((*a)["pooled"]["correlation"], "dimension"));
      ratio.add(number_or_nan((*a)["between"], "ratio_to_floor"));
      if (a->contains("comparison")) real.add(number_or_nan((*a)["comparison"], "share_orbit_steps_near_true_p"));
    }
    const std::string first = seeded("attractor", first_seed(o_.attractor_seeds));
    if (runs == 0) return missing(first);
    body_ << "\nOurs (the models of seeds " << o_.attractor_seeds << ", " << runs << " in all, 5 initial contexts each, independent random programs; docs/ATTRACTOR.md): one "
          << "invariant set in " << same << " of " << runs << " (between-orbit distance against a two-halves noise floor, ratio "
          << ratio.str(2) << "); correlation dimension of the pooled orbits " << dim.str(2)
          << "; share of orbit steps whose predicted input is one the robot really meets (within the clusters' radius of a "
             "travelled input) "
          << real.str(3) << ".\n";
    claim("Fig. 15: orbits from different contexts on one invariant set", "yes (one model)",
          std::to_string(same) + " of " + std::to_string(runs) + " models; dimension " + dim.str(2) +
              "; orbit steps predicting an input the robot meets " + real.str(3),
          same == runs ? "met" : "partly");
    command(first);
    figure(fs::path(step(first)->dir) / "attractor_fig15.png", "fig15_attractor.png", "Fig. 15: context orbits from 5 initial contexts");
  }

  void bakeoff() {
    const auto runs = per_seed("csd", o_.learn_seeds);
    if (runs.empty()) return;
    // Per method, in the order of the first model's summary.
    std::vector<std::string> methods;
    std::map<std::string, int> optimal, problems;
    std::map<std::string, Spread> excess, worst, ms;
    for (const auto& [seed, run] : runs) {
      const json& c = *run;
      if (!c.contains("bakeoff")) continue;
      for (const json& m : c["bakeoff"]["summary"]) {
        const std::string name = m["method"];
        if (!problems.count(name)) methods.push_back(name);
        optimal[name] += m["optimal_cost"].get<int>();
        problems[name] += m["problems"].get<int>();
        excess[name].add(number_or_nan(m, "median_excess_cost"));
        worst[name].add(number_or_nan(m, "max_excess_cost"));
        ms[name].add(number_or_nan(m, "median_ms"));
      }
    }
    if (methods.empty()) return;
    body_ << "\n## Beyond the paper: planner bake-off through the model\n\n"
          << "On each of " << runs.size() << " learned models, the same problems for every method (start and goal from the "
          << "model's test travels), " << (*runs.front().second)["bakeoff"]["iterations"]
          << " iterations or evaluations each; excess cost over the model's optimum (exhaustive search); per-model medians, "
             "median [min, max] over the models.\n\n"
          << "| method | finds the model's optimum | median excess cost | max excess cost | median ms |\n|---|---|---|---|---|\n";
    for (const std::string& m : methods)
      body_ << "| " << m << " | " << optimal[m] << " of " << problems[m] << " | " << excess[m].str(4) << " | " << worst[m].str(4) << " | "
            << ms[m].str(2) << " |\n";
    command(seeded("csd", figure_seed_));
  }

  const ReportOptions& o_;
  fs::path runs_;
  fs::path out_;
  std::vector<ReportStep> steps_;  // in the order they run
  std::map<fs::path, std::optional<json>> files_;
  std::vector<std::pair<uint64_t, json>> final_trials_;
  uint64_t figure_seed_ = 0;
  std::ostringstream head_, summary_, body_;
};

// Runs one step as a child `situated` (its output goes to the terminal: progress), records its
// command, wall time and exit code; false when it failed or a stop was requested.
bool run_step(const ReportStep& s, dds::ShutdownGuard& guard) {
  fs::create_directories(s.dir);
  launch::ProcessSpec spec;
  spec.name = s.name;
  spec.program = launch::executable_dir() + "/situated";
  spec.args = s.args;
  const auto t0 = std::chrono::steady_clock::now();
  launch::Process p(spec);
  std::optional<int> rc;
  while (!(rc = p.wait(kPollInterval))) {
    if (guard.requested()) {
      std::cerr << "report: stopping " << s.name << "\n";
      p.stop();
      return false;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ofstream(fs::path(s.dir) / kStepRecord)
      << json{{"command", command_line(s.args)}, {"args", s.args}, {"seconds", seconds}, {"exit_code", *rc}}.dump(1) << "\n";
  if (*rc != 0) std::cerr << "report: step " << s.name << " failed (exit " << *rc << "), see its output above\n";
  return *rc == 0 && fs::exists(fs::path(s.dir) / s.result);
}

}  // namespace

std::vector<ReportStep> report_steps(const ReportOptions& o, const std::string& runs_dir) {
  const fs::path runs(runs_dir);
  const std::string ws = o.workspace;
  std::vector<ReportStep> steps;
  // dds: the experiment runs services over DDS (and takes --domain).
  const auto add = [&](std::string name, std::string result, std::vector<std::string> args, std::string model = {},
                       bool dds = true) {
    const std::string dir = (runs / name).string();
    args.push_back("--out");
    args.push_back(dir);
    if (dds && o.domain >= 0) {
      args.push_back("--domain");
      args.push_back(std::to_string(o.domain));
    }
    steps.push_back({std::move(name), dir, std::move(result), std::move(args), std::move(model)});
  };
  // Planning and recovery learn their own model on the final trial's dataset size.
  const std::string final_size = std::to_string(parse_size_list(o.trials, "--trials", 2).back());
  const std::vector<std::string> training{"--iterations", std::to_string(o.iterations), "--max-runs", std::to_string(o.max_runs)};
  // --set entries: every entry for the experiments that run all services, the body's for wander.
  const auto with_sets = [&](std::vector<std::string> args, bool body_only) {
    for (const std::string& entry : o.set) {
      if (body_only && !is_body_service(parse_set_entry(entry).service)) continue;
      args.push_back("--set");
      args.push_back(entry);
    }
    return args;
  };
  const auto with_training = [&](std::vector<std::string> args) {
    args.insert(args.end(), training.begin(), training.end());
    return with_sets(std::move(args), false);
  };
  for (uint64_t seed : parse_seed_range(o.learn_seeds))
    add(seeded("wander", seed), "wander.json",
        with_sets({"experiment", "wander", "--workspace", ws, "--seed", std::to_string(seed)}, true));
  for (const std::string recipe : {"paper", "improved"})
    add("learn-" + recipe, "summary.json",
        with_training({"experiment", "learn", "--workspace", ws, "--seeds", o.learn_seeds, "--recipe", recipe, "--trials", o.trials,
                       "--tests", std::to_string(o.tests)}));
  for (uint64_t seed : parse_seed_range(o.learn_seeds)) {
    const fs::path run = runs / "learn-improved" / seed_dir(seed);
    add(seeded("csd", seed), "csd.json",
        {"experiment", "csd", "--checkpoint", (run / kCheckpoint).string(), "--sequence", (run / "learning.json").string(), "--seed",
         std::to_string(seed), "--d2-iterations", std::to_string(o.d2_iterations)},
        (run / kCheckpoint).string(), false);
  }
  for (uint64_t seed : parse_seed_range(o.attractor_seeds)) {
    const fs::path run = runs / "learn-improved" / seed_dir(seed);
    add(seeded("attractor", seed), "attractor.json",
        with_sets({"experiment", "attractor", "--checkpoint", (run / kCheckpoint).string(), "--sequence",
                   (run / "learning.json").string(), "--seed", std::to_string(seed), "--steps", std::to_string(o.attractor_steps)},
                  false),
        (run / kCheckpoint).string());
  }
  add("recovery", "summary.json",
      with_training({"experiment", "recovery", "--workspace", ws, "--seeds", o.recovery_seeds, "--trials", final_size,
                     "--disturbances", std::to_string(o.disturbances)}));
  for (const PlannerVariant* variant : chosen_planners(o))
    for (uint64_t seed : parse_seed_range(o.plan_seeds)) {
      const PlannerVariant& planner = *variant;
      std::vector<std::string> args{"experiment", "plan", "--workspace", ws, "--seed", std::to_string(seed), "--trials", final_size,
                                    "--pairs", std::to_string(o.pairs)};
      args.insert(args.end(), planner.args.begin(), planner.args.end());
      add(seeded(std::string("plan-") + planner.name, seed), "planning.json", with_training(std::move(args)));
    }
  return steps;
}

std::string report_markdown(const ReportOptions& o, const std::string& runs_dir, const std::vector<ReportStep>& steps,
                            const std::string& out_dir) {
  return Report(o, runs_dir, steps, out_dir).markdown();
}

int run_report(const ReportOptions& options) {
  ReportOptions o = options;
  if (o.runs.empty()) o.runs = (fs::path(o.out) / "runs").string();
  // Checks the seed lists and the workspace before anything runs.
  for (const std::string* s : {&o.learn_seeds, &o.plan_seeds, &o.recovery_seeds, &o.attractor_seeds}) parse_seed_range(*s);
  parse_size_list(o.trials, "--trials", 2);
  chosen_planners(o);
  workspace::resolve_workspace(o.workspace, workspace::default_search_dirs());
  for (const std::string& entry : o.set) parse_set_entry(entry);
  (void)chain_config_from_sets(o.set);  // a bad body parameter or value fails here, naming the entry
  dds::ShutdownGuard guard;
  const fs::path sweep = fs::path(o.runs) / "learn-improved";

  // Two passes: first every step that learns (or needs no model), then those on learned models.
  int failed = 0;
  const std::vector<ReportStep> steps = report_steps(o, o.runs);
  for (const bool on_model : {false, true}) {
    for (size_t i = 0; i < steps.size(); ++i) {
      const ReportStep& s = steps[i];
      if (s.model.empty() == on_model) continue;
      bool done = fs::exists(fs::path(s.dir) / s.result);
      if (done && !o.rerun) {
        // A result the report ran with other options (--set, --iterations, ...) is not this step's.
        const std::optional<json> rec = load_json(fs::path(s.dir) / kStepRecord);
        if (rec && rec->contains("command") && (*rec)["command"].is_string() && recorded_options(*rec) != result_options(s.args)) {
          std::cout << "report: [" << i + 1 << "/" << steps.size() << "] " << s.name << ": " << s.dir << " was made by `"
                    << (*rec)["command"].get<std::string>() << "`, another command: "
                    << (o.collect_only ? "collected all the same (--collect-only)" : "running it again") << "\n";
          done = o.collect_only;
        }
        // A result on a model learned again since (the sweep ran again with other options) is stale.
        std::error_code ec;
        if (on_model && fs::exists(s.model) &&
            fs::last_write_time(s.model, ec) > fs::last_write_time(fs::path(s.dir) / s.result, ec) && !o.collect_only) {
          std::cout << "report: [" << i + 1 << "/" << steps.size() << "] " << s.name << ": its model " << s.model
                    << " is newer than its result: running it again\n";
          done = false;
        }
      }
      if (done && !o.rerun) {
        std::cout << "report: [" << i + 1 << "/" << steps.size() << "] " << s.name << ": collected from " << s.dir << "\n";
        continue;
      }
      if (o.collect_only) {
        std::cout << "report: [" << i + 1 << "/" << steps.size() << "] " << s.name << ": not run (--collect-only)\n";
        continue;
      }
      if (on_model && !fs::exists(s.model)) {
        std::cerr << "report: " << s.name << " skipped: no model at " << s.model << "\n";
        ++failed;
        continue;
      }
      std::cout << "report: [" << i + 1 << "/" << steps.size() << "] " << s.name << ": " << command_line(s.args) << std::endl;
      if (!run_step(s, guard)) ++failed;
      if (guard.requested()) {
        std::cerr << "report: interrupted; run it again to resume\n";
        return kExitInterrupted;
      }
    }
  }
  // The Table 1 figure: both sweeps' summaries beside the paper.
  const fs::path paper_summary = fs::path(o.runs) / "learn-paper" / "summary.json";
  const fs::path improved_summary = sweep / "summary.json";
  if (fs::exists(paper_summary) || fs::exists(improved_summary))
    run_plot("report_plot.py", {"table1", (fs::path(o.runs) / "table1.png").string(), paper_summary.string(), improved_summary.string()});
  fs::create_directories(o.out);
  const fs::path md = fs::path(o.out) / "report.md";
  std::ofstream(md) << report_markdown(o, o.runs, steps, o.out);
  std::cout << "wrote " << md.string() << (failed ? " (" + std::to_string(failed) + " step(s) failed or were skipped)" : "") << "\n";
  return failed ? kExitFailure : 0;
}

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* c = app.add_subcommand(
      "report",
      "run (or collect) every experiment on one workspace and write OUT/report.md with figures: each result of the paper "
      "(Table 1, Figs. 3, 6, 7, 8, 10, 11, 12, 13, 15) beside ours, with commands, seeds and spread; a step whose result is "
      "already in --runs is collected, so an interrupted report resumes");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path")->capture_default_str();
  c->add_option("--out", o->out, "directory of report.md and figures/")->capture_default_str();
  c->add_option("--runs", o->runs, "directory of the experiments' runs (default OUT/runs)");
  c->add_option("--learn-seeds", o->learn_seeds, "seeds of the Table 1 sweeps (A..B)")->capture_default_str();
  c->add_option("--plan-seeds", o->plan_seeds, "seeds of the planning runs, CSD and steepest descent")->capture_default_str();
  c->add_option("--recovery-seeds", o->recovery_seeds, "seeds of the recovery experiment")->capture_default_str();
  c->add_option("--attractor-seeds", o->attractor_seeds, "learning seeds whose models the attractor is measured on")
      ->capture_default_str();
  c->add_option("--trials", o->trials, "dataset sizes of the learning trials")->capture_default_str();
  c->add_option("--planners", o->planners, "planners of the planning study, comma-separated (csd is required)")
      ->capture_default_str();
  c->add_option("--tests", o->tests, "test travels per learning trial of the Table 1 sweeps")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--iterations", o->iterations, "BPTT iterations per training run, every learning step (paper: 20000)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--max-runs", o->max_runs, "training runs from fresh weights at most, every learning step")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--pairs", o->pairs, "goals per planning seed")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--disturbances", o->disturbances, "obstacles per recovery seed")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--d2-iterations", o->d2_iterations, "CSD iterations per d2 value (paper: 40000)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--attractor-steps", o->attractor_steps, "closed-loop steps per orbit (paper: 2000)")
      ->capture_default_str()
      ->check(CLI::Range(200, 1000000));
  c->add_option("--domain", o->domain, "DDS domain of every experiment (default: each picks a free one of its own)")
      ->check(CLI::Range(0u, dds::kMaxLoopbackDomain));
  c->add_option("--set", o->set,
                "service.param=value for every experiment that runs that service (repeatable; wander takes the body's "
                "only), e.g. world_simulator.range_finder.period=0.025: a report of another robot or model");
  c->add_flag("--rerun", o->rerun, "run every step, even those whose result is already in --runs");
  c->add_flag("--collect-only", o->collect_only, "run nothing: write the report from what is in --runs");
  set_action(*c, [o] { return run_report(*o); });
}

}  // namespace situated::tools
