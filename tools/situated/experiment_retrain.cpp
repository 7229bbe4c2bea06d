#include "experiment_retrain.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "experiment_common.hpp"
#include "experiment_learn.hpp"
#include "plots.hpp"
#include "retrain_eval.hpp"
#include "situated/model_trainer/node.hpp"
#include "situated/model_trainer/training.hpp"
#include "situated/service/params.hpp"
#include "situated/situator/node.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// Training seeds of ensemble members: member m starts at train.seed + m * this, beyond the
// seeds of the restarts of member m - 1 (run r of a protocol uses train.seed + r).
constexpr std::uint64_t kMemberSeedStride = 1000;

struct Source {
  std::string path;
  std::string name;  // the run folder's name (seed-3) or the file's stem
  std::uint64_t seed = 1;
  std::vector<retrain::Event> sequence;
};

Source read_source(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  const json d = json::parse(in, nullptr, false);
  if (d.is_discarded()) throw std::runtime_error(path.string() + ": not JSON");
  if (!d.contains("sequence") || !d["sequence"].is_array() || d["sequence"].empty())
    throw std::runtime_error(path.string() + ": no \"sequence\" (not a learning.json of experiment learn)");
  Source s;
  s.path = path.string();
  s.name = path.parent_path().filename().string();
  s.seed = d.value("seed", std::uint64_t{1});
  Eigen::Index width = -1;
  for (const json& e : d["sequence"]) {
    const std::string where = path.string() + ": sequence[" + std::to_string(s.sequence.size()) + "]";
    if (!e.contains("p") || !e["p"].is_array() || !e.contains("x") || !e["x"].is_number_integer())
      throw std::runtime_error(where + " has no p list or no integer x");
    retrain::Event ev;
    ev.p.resize(static_cast<Eigen::Index>(e["p"].size()));
    for (size_t i = 0; i < e["p"].size(); ++i) {
      if (!e["p"][i].is_number() || !std::isfinite(e["p"][i].get<double>()))
        throw std::runtime_error(where + ".p[" + std::to_string(i) + "] is not a finite number");
      ev.p(static_cast<Eigen::Index>(i)) = e["p"][i].get<double>();
    }
    if (width < 0) width = ev.p.size();
    if (ev.p.size() != width || width == 0)
      throw std::runtime_error(where + ".p has " + std::to_string(ev.p.size()) + " units, the first event " +
                               std::to_string(width));
    ev.x = e["x"].get<int>();
    s.sequence.push_back(std::move(ev));
  }
  return s;
}

// A learning.json, a run folder holding one, or a sweep folder of seed-*/learning.json.
std::vector<Source> read_sources(const std::string& from) {
  const fs::path p(from);
  std::vector<fs::path> files;
  if (fs::is_regular_file(p)) {
    files.push_back(p);
  } else if (fs::is_regular_file(p / "learning.json")) {
    files.push_back(p / "learning.json");
  } else if (fs::is_directory(p)) {
    for (const fs::directory_entry& e : fs::directory_iterator(p))
      if (e.is_directory() && fs::is_regular_file(e.path() / "learning.json")) files.push_back(e.path() / "learning.json");
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) throw std::invalid_argument("--from: " + from + " holds no learning.json");
  std::vector<Source> out;
  for (const fs::path& f : files) out.push_back(read_source(f));
  return out;
}

// The model trainer's and the situator's parameters as their services would start them in
// experiment learn: defaults, the recipe, the run's seed, then the --set entries.
struct Configs {
  model_trainer::NodeConfig trainer;
  situator::SituatorConfig situator;
};

Configs configs_for(const RetrainOptions& o, std::uint64_t seed) {
  LearnOptions lo;
  lo.recipe = o.recipe;
  lo.set = o.set;
  apply_recipe(lo);
  Configs c;
  c.trainer = model_trainer::default_node_config();
  situator::NodeConfig sit = situator::default_node_config();
  service::Params tp, sp;
  model_trainer::declare(tp, c.trainer);
  situator::declare(sp, sit);
  tp.set("train.mode", lo.train_mode, "--recipe");
  tp.set("train.iterations", std::to_string(o.iterations), "--iterations");
  tp.set("max_runs", std::to_string(o.max_runs), "--max-runs");
  tp.set("train.seed", std::to_string(seed), "the run's seed");
  sp.set("seed", std::to_string(seed), "the run's seed");
  for (const std::string& entry : lo.set) {
    const SetEntry e = parse_set_entry(entry);
    if (e.service == "model_trainer") tp.set(e.name, e.value, "--set " + entry);
    else if (e.service == "situator") sp.set(e.name, e.value, "--set " + entry);
    else throw std::invalid_argument("--set " + entry + ": retrain runs only model_trainer and situator");
  }
  model_trainer::validate(c.trainer);
  situator::validate(sit.situator);
  c.situator = sit.situator;
  return c;
}

// "6,6,6,0,2" -> levels per unit: 0 (not rounded) or 2..1000.
std::vector<int> parse_snap(const std::string& text) {
  std::vector<int> out;
  if (text.empty()) return out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || v < 0 || v == 1 || v > 1000)
      throw std::invalid_argument("--snap: '" + part + "' is not 0 (not rounded) or a level count 2..1000");
    out.push_back(v);
  }
  return out;
}

struct Job {
  size_t source = 0;
  uint32_t samples = 0;
};

json travel_json(const retrain::TestTravel& t) {
  json j{{"start", t.start}, {"situated", t.situated}, {"steps", t.steps},
         {"memoryless_steps", t.memoryless_steps > 0 ? json(t.memoryless_steps) : json(nullptr)}};
  if (t.situated) {
    j["situated_at"] = t.situated_at;
    j["mspe"] = t.mspe;
    j["step_mse"] = t.step_mse;
    j["unit_mse"] = t.unit_mse;
    j["mspe_mean_baseline"] = t.mspe_mean_baseline;
    j["mspe_memoryless"] = t.mspe_memoryless;
    j["one_step_mse_after_situated"] = t.one_step_after_situated;
  }
  return j;
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json run_job(const RetrainOptions& o, const Source& s, uint32_t n) {
  if (n >= s.sequence.size())
    throw std::invalid_argument(s.path + ": " + std::to_string(s.sequence.size()) + " events, too few to train on " +
                                std::to_string(n) + " and test after them");
  const Configs c = configs_for(o, s.seed);
  rnn::Dataset data;
  const Eigen::Index P = s.sequence.front().p.size();
  if (P != c.trainer.sizes.p)
    throw std::invalid_argument(s.path + ": p has " + std::to_string(P) + " units, model_trainer.sizes.p is " +
                                std::to_string(c.trainer.sizes.p));
  data.p.resize(P, n);
  data.x.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    data.p.col(i) = s.sequence[i].p;
    data.x(i) = s.sequence[i].x;
  }
  std::vector<rnn::ForwardModel> models;
  json members = json::array();
  double seconds = 0.0;
  long iterations = 0;
  for (int m = 0; m < o.ensemble; ++m) {
    model_trainer::ProtocolConfig pc = c.trainer.protocol;
    pc.train.seed += static_cast<std::uint64_t>(m) * kMemberSeedStride;
    const model_trainer::ProtocolResult r = model_trainer::train_protocol(data, c.trainer.sizes, pc);
    models.push_back(r.best.trained.model);
    seconds += r.seconds;
    iterations += r.total_iterations;
    members.push_back({{"train_seed", pc.train.seed}, {"runs", r.runs}, {"iterations", r.total_iterations},
                       {"mse_per_output_unit", r.best.mse_per_output_unit}, {"converged", r.converged},
                       {"seconds", r.seconds}});
  }
  retrain::TestConfig tc = retrain::test_config_defaults();
  tc.tests = o.tests;
  tc.lookahead = o.lookahead;
  tc.max_steps = o.max_steps;
  tc.situator = c.situator;
  tc.snap_levels = parse_snap(o.snap);
  const std::size_t first = o.test_from < 0 ? n : static_cast<std::size_t>(o.test_from);
  if (first >= s.sequence.size())
    throw std::invalid_argument("--test-from " + std::to_string(o.test_from) + ": " + s.path + " has only " +
                                std::to_string(s.sequence.size()) + " events");
  if (first < n) tc.end = n;  // on the training data: stay within it
  const retrain::Evaluation ev = retrain::evaluate(models, s.sequence, n, first, tc);
  json travels = json::array();
  for (const retrain::TestTravel& t : ev.travels) travels.push_back(travel_json(t));
  double train_mse = 0.0;
  for (const json& m : members) train_mse += m["mse_per_output_unit"].get<double>() / static_cast<double>(members.size());
  return {{"samples", n},
          {"members", members},
          {"iterations", iterations},
          {"restarts", members.front()["runs"].get<int>() - 1},
          {"train_seconds", seconds},
          {"mse_per_output_unit", train_mse},
          {"tests", ev.travels.size()},
          {"situated_tests", ev.situated},
          {"avg_steps_to_situate", num(ev.avg_steps)},
          {"avg_steps_memoryless", num(ev.avg_memoryless_steps)},
          {"mspe", num(ev.mspe)},
          {"mspe_mean_baseline", num(ev.mspe_mean_baseline)},
          {"mspe_memoryless", num(ev.mspe_memoryless)},
          {"one_step_mse_after_situated", num(ev.one_step_after_situated)},
          {"test_travels", travels}};
}


std::string spread_cell(std::vector<double> v, int digits) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return "-";
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return fixed(median(v), digits) + " [" + fixed(*lo, digits) + ", " + fixed(*hi, digits) + "]";
}

json summarize(const json& runs, const std::vector<uint32_t>& sizes, const RetrainOptions& o, std::ostream& md) {
  md << "| samples | train MSE | restarts | steps to situate (memoryless) | MSPE | MSPE mean baseline | MSPE memoryless "
        "| one-step MSE after situated | paper: steps / MSPE |\n|---|---|---|---|---|---|---|---|---|\n";
  json rows = json::array();
  for (size_t k = 0; k < sizes.size(); ++k) {
    std::map<std::string, std::vector<double>> f;
    for (const json& r : runs) {
      const json& t = r["trials"][k];
      for (const char* key : {"mse_per_output_unit", "restarts", "avg_steps_to_situate", "avg_steps_memoryless", "mspe",
                              "mspe_mean_baseline", "mspe_memoryless", "one_step_mse_after_situated"})
        if (t[key].is_number()) f[key].push_back(t[key].get<double>());
    }
    std::string paper = "-";
    for (const PaperTrial& p : kPaperTable1)
      if (static_cast<uint32_t>(p.samples) == sizes[k]) paper = fixed(p.steps, 1) + " / " + fixed(p.mspe, 3);
    md << "| " << sizes[k] << " | " << spread_cell(f["mse_per_output_unit"], 4) << " | " << spread_cell(f["restarts"], 0)
       << " | " << spread_cell(f["avg_steps_to_situate"], 1) << " (" << fixed(median(f["avg_steps_memoryless"]), 1)
       << ") | " << spread_cell(f["mspe"], 4) << " | " << spread_cell(f["mspe_mean_baseline"], 4) << " | "
       << spread_cell(f["mspe_memoryless"], 4) << " | " << spread_cell(f["one_step_mse_after_situated"], 4) << " | "
       << paper << " |\n";
    json row{{"samples", sizes[k]}};
    for (const auto& [key, v] : f) row[key] = {{"median", num(median(v))}, {"n", v.size()}};
    rows.push_back(std::move(row));
  }
  md << "\nmedian [min, max] over " << runs.size() << " recorded sequences; recipe " << o.recipe;
  for (const std::string& s : o.set) md << ", `" << s << "`";
  md << "; " << o.iterations << " iterations per run, at most " << o.max_runs << " runs";
  if (o.ensemble > 1) md << ", ensembles of " << o.ensemble << " models";
  md << "; " << o.tests << " test travels of " << o.lookahead << " lookahead steps "
     << (o.test_from < 0 ? std::string("after the training samples") : "from event " + std::to_string(o.test_from)) << ".\n";
  return rows;
}

}  // namespace

int run_retrain(const RetrainOptions& o) {
  if (o.tests < 1 || o.lookahead < 1 || o.max_steps < 3) throw std::invalid_argument("--tests, --lookahead >= 1, --max-steps >= 3");
  if (o.ensemble < 1) throw std::invalid_argument("--ensemble must be >= 1");
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  if (o.iterations < 1 || o.max_runs < 1) throw std::invalid_argument("--iterations and --max-runs must be >= 1");
  const std::vector<uint32_t> sizes = parse_size_list(o.samples, "--samples", 2);
  (void)parse_snap(o.snap);
  const std::vector<Source> sources = read_sources(o.from);
  (void)configs_for(o, 1);  // a bad --set or recipe fails here, before any training
  fs::create_directories(o.out);

  std::vector<Job> jobs;
  for (size_t s = 0; s < sources.size(); ++s)
    for (uint32_t n : sizes) jobs.push_back({s, n});
  std::vector<json> results(jobs.size());
  std::vector<std::string> errors(jobs.size());
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  std::mutex log_mu;
  auto worker = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      try {
        results[j] = run_job(o, sources[jobs[j].source], jobs[j].samples);
      } catch (const std::exception& e) {
        errors[j] = e.what();
      }
      const std::lock_guard<std::mutex> lock(log_mu);
      const size_t d = ++done;
      std::cerr << "retrain: " << d << "/" << jobs.size() << " " << sources[jobs[j].source].name << " "
                << jobs[j].samples << " samples: "
                << (errors[j].empty() ? "MSPE " + fixed(number_or_nan(results[j]["mspe"]), 4) +
                                            ", steps " + fixed(number_or_nan(results[j]["avg_steps_to_situate"]), 1)
                                      : errors[j])
                << "\n";
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(o.jobs, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::runtime_error(e);

  json runs = json::array();
  for (size_t s = 0; s < sources.size(); ++s) {
    json trials = json::array();
    for (size_t j = 0; j < jobs.size(); ++j)
      if (jobs[j].source == s) trials.push_back(results[j]);
    runs.push_back({{"source", sources[s].path}, {"name", sources[s].name}, {"seed", sources[s].seed},
                    {"events", sources[s].sequence.size()}, {"trials", trials}});
  }
  std::ofstream md(fs::path(o.out) / "summary.md");
  std::ostringstream table;
  const json rows = summarize(runs, sizes, o, table);
  md << "# situated experiment retrain\n\n" << table.str();
  std::cout << table.str();
  const json out{{"options", {{"from", o.from}, {"samples", o.samples}, {"recipe", o.recipe}, {"set", o.set},
                              {"iterations", o.iterations}, {"max_runs", o.max_runs}, {"ensemble", o.ensemble},
                              {"tests", o.tests}, {"lookahead", o.lookahead}, {"max_steps", o.max_steps},
                              {"test_from", o.test_from}}},
                 {"runs", runs},
                 {"summary", rows}};
  std::ofstream(fs::path(o.out) / "retrain.json") << out.dump(1) << "\n";
  const fs::path figure = fs::path(o.out) / "retrain.png";
  const bool drawn = o.plot && run_plot("retrain_plot.py", {figure.string(), (fs::path(o.out) / "retrain.json").string()});
  std::cerr << "retrain: wrote " << (fs::path(o.out) / "retrain.json").string() << ", summary.md"
            << (drawn ? ", retrain.png" : "") << "\n";
  return 0;
}

void add_experiment_retrain_command(CLI::App& experiment) {
  auto o = std::make_shared<RetrainOptions>();
  CLI::App* c = experiment.add_subcommand(
      "retrain", "Table 1 offline: train on the first N events of recorded learning runs and replay the test of "
                 "section 5.1 on the events after them (no robot, no DDS; deterministic)");
  c->add_option("--from", o->from, "learning.json, a run folder, or a sweep folder of seed-*/learning.json")->required();
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--samples", o->samples, "dataset sizes (paper: 49,102,193)")->capture_default_str();
  c->add_option("--recipe", o->recipe, "paper or improved (as experiment learn; docs/LEARNING.md)")->capture_default_str();
  c->add_option("--iterations", o->iterations, "BPTT iterations per run (paper: 20000)")->capture_default_str();
  c->add_option("--max-runs", o->max_runs, "runs from fresh weights per training at most")->capture_default_str();
  c->add_option("--ensemble", o->ensemble, "models per size; the lookahead is their mean (beyond the paper)")
      ->capture_default_str();
  c->add_option("--tests", o->tests, "test travels per size (paper: 10)")->capture_default_str();
  c->add_option("--lookahead", o->lookahead, "steps of each test's motor program (paper: 7)")->capture_default_str();
  c->add_option("--max-steps", o->max_steps, "open-loop steps after which a test counts as not situated")->capture_default_str();
  c->add_option("--snap", o->snap, "levels per unit, e.g. 6,6,6,0,2: round each closed-loop input to the lattice "
                 "values (0: leave the unit; beyond the paper)");
  c->add_option("--test-from", o->test_from, "first event of the test travels (-1: right after the training samples; "
                 "0: on the training data itself, the travels then kept within it)")->capture_default_str();
  c->add_option("--jobs", o->jobs, "trainings at once (threads)")->capture_default_str();
  c->add_option("--set", o->set, "model_trainer.param=value or situator.param=value (repeatable)")->take_all();
  c->add_flag("!--no-plot", o->plot, "skip the figure");
  set_action(*c, [o] { return run_retrain(*o); });
}

}  // namespace situated::tools
