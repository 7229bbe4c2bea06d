#include "experiment_learn.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "experiment_common.hpp"
#include "learn_eval.hpp"
#include "learn_session.hpp"
#include "plots.hpp"
#include "true_poses.hpp"
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using learn_eval::Vec;
using namespace learn;

namespace {

// The situator's rule (section 5.1), for scoring the baselines the same way.
constexpr double kSituatedThreshold = 0.15;  // per-unit error (paper)
constexpr int kSituatedSuccesses = 2;        // in succession (paper)
// The lattice address (units 0-2) and the terminal flag (unit 4) of p: what a memoryless
// predictor can key on (unit 3, the travel distance, is continuous). See docs/LEARNING.md.
const std::vector<int> kKeyUnits{0, 1, 2, 4};

constexpr const PaperTrial (&kPaper)[3] = kPaperTable1;

json vec_json(const Vec& v) {
  json j = json::array();
  for (double x : v) j.push_back(std::round(x * 1e5) / 1e5);
  return j;
}
json vecs_json(const std::vector<Vec>& v) {
  json j = json::array();
  for (const Vec& x : v) j.push_back(vec_json(x));
  return j;
}

std::vector<Vec> split_steps(const Vec& flat, uint32_t width) {
  std::vector<Vec> out;
  for (size_t k = 0; width > 0 && k + width <= flat.size(); k += width) out.emplace_back(flat.begin() + static_cast<long>(k), flat.begin() + static_cast<long>(k + width));
  return out;
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Until the situator has model `version`: a one-step lookahead from its current state is
// answered with its model's version, so no input is needed (the robot may be held).
void wait_for_situator_model(Observer& obs, ServiceSet& services, dds::Writer<msgs::LookaheadRequest>& look,
                             uint32_t request, uint32_t version) {
  constexpr uint32_t kProbeIds = 1u << 30;  // apart from the test travels' episode ids
  constexpr uint32_t kAttempts = 1000;
  for (uint32_t attempt = 0; attempt < kAttempts; ++attempt) {
    const uint32_t id = kProbeIds + request * kAttempts + attempt;
    msgs::LookaheadRequest r{};
    r.id = id;
    std::vector<uint8_t> program{0};
    msgs::borrow(r.program, program);
    look.write(r);
    obs.pump_until(services, [&] { return obs.replies.count(id) > 0; });
    if (obs.replies.at(id).model_version == version) return;
    obs.pump(services);  // the model is on its way: ask again after a wait
  }
  throw std::runtime_error("the situator did not take model v" + std::to_string(version));
}

// One test travel (section 5.1): situate in open loop from a random context, then the
// lookahead for the next `lookahead` decisions against what the robot meets.
json run_test(Observer& obs, ServiceSet& services, dds::Writer<msgs::SituatorCommand>& cmd,
              dds::Writer<msgs::LookaheadRequest>& look, uint32_t episode, uint32_t from_seq, uint32_t model_version,
              const LearnOptions& o, const Vec& mean, const learn_eval::Memoryless& memoryless) {
  const size_t k = static_cast<size_t>(o.lookahead);
  const size_t max_steps = static_cast<size_t>(o.max_steps);
  // The situations of this episode, collected as they arrive (the list of all of them grows
  // with every event the robot meets).
  std::vector<const Sit*> es;
  size_t scanned = 0;
  auto collect = [&] {
    for (; scanned < obs.sits.size(); ++scanned)
      if (obs.sits[scanned].episode == episode) es.push_back(&obs.sits[scanned]);
  };
  long situated_at = -1;  // index in es of the first situated step
  // A RESET that is not answered within a generous number of situations is sent again.
  constexpr int kResets = 3;
  const size_t budget = max_steps + k + 100;  // situations, beyond the replayed ones
  bool complete = false;
  for (int attempt = 0; attempt < kResets && !complete; ++attempt) {
    // The travel starts at input from_seq wherever the robot is now: the situator waits for
    // it, or replays it from the inputs it kept.
    msgs::SituatorCommand c{};
    c.id = episode;
    c.action = msgs::situator_command::kReset;
    c.from_seq = from_seq;
    cmd.write(c);
    scanned = obs.sits.size();
    const size_t sits_at_reset = obs.sits.size();
    const uint32_t passed = obs.inputs.empty() ? 0 : obs.inputs.back().seq;
    obs.pump_until(services, [&] {
      collect();
      for (size_t i = 0; situated_at < 0 && i < es.size() && i < max_steps; ++i)
        if (es[i]->situated) situated_at = static_cast<long>(i);
      if (situated_at >= 0)
        complete = es.size() >= static_cast<size_t>(situated_at) + k + 1 &&
                   obs.input(es[static_cast<size_t>(situated_at) + k - 1]->seq) != nullptr;
      else
        complete = es.size() >= max_steps;
      const size_t replayed = passed >= from_seq ? passed - from_seq + 1 : 0;
      return complete || obs.sits.size() > sits_at_reset + replayed + budget;
    });
    if (!complete) {
      std::cerr << "  episode " << episode << ": no answer to the RESET after " << budget << " situations"
                << (attempt + 1 < kResets ? ", sending it again\n" : "\n");
      es.clear();
      situated_at = -1;
    }
  }
  if (!complete) throw std::runtime_error("the situator did not answer RESET " + std::to_string(episode));
  for (const Sit* s : es)
    if (s->model_version != model_version) throw std::runtime_error("the situator changed its model during a test");
  if (es.front()->seq < from_seq || (obs.input(from_seq) != nullptr && es.front()->seq != from_seq))
    throw std::runtime_error("episode " + std::to_string(episode) + " started at input " +
                             std::to_string(es.front()->seq) + ", not at " + std::to_string(from_seq) +
                             " (is it beyond the situator's history?)");
  if (situated_at < 0) es.resize(max_steps);
  else es.resize(static_cast<size_t>(situated_at) + k + 1);

  // The last input this travel used: the next one starts after it.
  json t{{"episode", episode},
         {"start_seq", es.front()->seq},
         {"end_seq", es.back()->seq},
         {"situated", situated_at >= 0}};
  // The memoryless predictor situated by the same rule on the same travel.
  std::vector<learn_eval::Step> travel;
  for (const Sit* s : es) {
    const Input* in = obs.input(s->seq);
    travel.push_back({s->p, in != nullptr ? in->x : 0});
  }
  const int ml_steps = learn_eval::steps_to_situate(learn_eval::memoryless_errors(memoryless, travel),
                                                    kSituatedThreshold, kSituatedSuccesses);
  t["memoryless_steps"] = ml_steps > 0 ? json(ml_steps) : json(nullptr);
  if (situated_at < 0) {
    t["steps"] = o.max_steps;
    return t;
  }
  const size_t at = static_cast<size_t>(situated_at);
  const Sit& s0 = *es[at];
  t["steps"] = s0.steps;
  t["situated_seq"] = s0.seq;

  // eq. (2) in closed loop from the situated state (p_n, c_n) with the decisions x_n..x_{n+k-1}
  // the robot took next (random branching: a random motor program).
  std::vector<uint8_t> program;
  std::vector<int> program_i;
  std::vector<Vec> actual, one_step_errors;
  for (size_t j = 0; j < k; ++j) {
    program.push_back(static_cast<uint8_t>(obs.input(es[at + j]->seq)->x));
    program_i.push_back(program.back());
    actual.push_back(es[at + j + 1]->p);
    one_step_errors.push_back(es[at + j + 1]->error);
  }
  msgs::LookaheadRequest r{};
  r.id = episode;
  std::vector<float> cf(s0.context.begin(), s0.context.end()), pf(s0.p.begin(), s0.p.end());
  msgs::borrow(r.context, cf);
  msgs::borrow(r.p0, pf);
  msgs::borrow(r.program, program);
  look.write(r);
  obs.pump_until(services, [&] { return obs.replies.count(episode) > 0; });
  const Reply& rep = obs.replies.at(episode);
  if (!rep.error.empty()) throw std::runtime_error("lookahead refused: " + rep.error);
  const std::vector<Vec> predicted = split_steps(rep.predicted, rep.p_dim);
  const std::vector<Vec> contexts = split_steps(rep.contexts, static_cast<uint32_t>(s0.context.size()));
  if (predicted.size() != k) throw std::runtime_error("lookahead reply with the wrong number of steps");

  const std::vector<Vec> mean_pred(k, mean);
  const std::vector<Vec> ml_pred = memoryless.lookahead(s0.p, program_i);
  double one_step = 0.0;
  for (const Vec& e : one_step_errors)
    for (double v : e) one_step += v * v;
  one_step /= static_cast<double>(k * s0.p.size());
  t["program"] = program_i;
  t["p0"] = vec_json(s0.p);
  t["context0"] = vec_json(s0.context);
  t["actual"] = vecs_json(actual);
  t["predicted"] = vecs_json(predicted);
  t["contexts"] = vecs_json(contexts);
  t["mspe"] = learn_eval::mse(predicted, actual);
  t["mspe_mean_baseline"] = learn_eval::mse(mean_pred, actual);
  t["mspe_memoryless"] = learn_eval::mse(ml_pred, actual);
  t["one_step_mse_after_situated"] = one_step;
  return t;
}

}  // namespace

json learn::sequence_json(const Observer& obs) {
  json sequence = json::array();
  for (const Input& in : obs.inputs) {
    const auto pose = obs.poses.find(in.seq);
    // p unrounded: `experiment retrain` trains on exactly what the trainer did.
    sequence.push_back({{"seq", in.seq},
                        {"x", in.x},
                        {"p", in.p},
                        {"pose", pose == obs.poses.end()
                                     ? json(nullptr)
                                     : json{{"x", pose->second.x}, {"y", pose->second.y}, {"yaw", pose->second.yaw}}}});
  }
  return sequence;
}

json learn::sequence_document(json sequence, const std::string& ws_path, const std::vector<std::string>& sets) {
  return json{{"sequence", std::move(sequence)}, {"workspace_path", ws_path}, {"set", sets}};
}

std::vector<learn::ServiceCommand> learn::service_commands(
    const LearnOptions& o, uint64_t seed, const fs::path& dir, const std::string& ws_path,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& extra) {
  const std::vector<uint32_t> sizes = parse_size_list(o.trials, "--trials", 2);
  const uint32_t codebook_after = o.codebook_after > 0 ? o.codebook_after : sizes.front();
  const std::string s = std::to_string(seed);
  std::vector<ServiceCommand> out;
  auto add = [&](const std::string& name, const std::vector<std::string>& args) {
    out.push_back({name, service_args(o.set, name, args)});
  };
  add("model_trainer", {"--state_dir", (dir / "state" / "trainer").string(), "--train_at", "", "--train.mode", o.train_mode,
                        "--train.iterations", std::to_string(o.iterations), "--max_runs", std::to_string(o.max_runs),
                        "--train.seed", s});
  add("situator", {"--seed", s});
  add("kohonen_encoder", {"--state_dir", (dir / "state" / "encoder").string(), "--train_after", std::to_string(codebook_after),
                          "--train.seed", s});
  for (const auto& [name, args] : extra) add(name, args);
  add("branch_detector", {"--seed", s, "--wait_event_subscribers", "2"});
  add("sensor_driver", {});
  add("world_simulator", {"--workspace", ws_path, "--seed", s, "--wait_truth_subscribers", "1",
                          "--range_finder.noise_sigma", std::to_string(o.noise_sigma),
                          "--slip_sigma", std::to_string(o.slip_sigma)});
  return out;
}

json learn::run_seed(const LearnOptions& o, uint64_t seed, const fs::path& dir, const std::string& ws_path,
                     dds::Participant& participant, int domain, const Hooks& hooks) {
  const std::vector<uint32_t> sizes = parse_size_list(o.trials, "--trials", 2);
  if (!hooks.attach) {
    fs::remove_all(dir / "state");  // a fresh robot: no samples, no map, no model
    fs::create_directories(dir / "state");
  }
  const uint32_t codebook_after = o.codebook_after > 0 ? o.codebook_after : sizes.front();
  std::cerr << "learn: seed " << seed << ", domain " << domain << ", trials " << o.trials << ", "
            << o.train_mode << (hooks.attach ? ", the services running there" : "") << "\n";

  namespace t = msgs::topics;
  dds::Writer<msgs::TrainRequest> train_out(participant, dds::ros_topic_name("", t::kTrainRequest),
                                            t::qos(t::kTrainRequest, true));
  dds::Writer<msgs::SituatorCommand> cmd_out(participant, dds::ros_topic_name("", t::kSituatorCommand),
                                             t::qos(t::kSituatorCommand, true));
  dds::Writer<msgs::LookaheadRequest> look_out(participant, dds::ros_topic_name("", t::kLookaheadRequest),
                                               t::qos(t::kLookaheadRequest, true));
  Observer obs(participant, o.timeout);
  // Each event's true pose, for the recorded sequence: the experiment's reader, or one of its own.
  std::optional<TruePoses> own;
  TruePoses& truth = hooks.truth != nullptr ? *hooks.truth : own.emplace(participant);
  obs.on_pump = [&] {
    truth.pump();
    for (const auto& [seq, pose] : truth.take_resolved()) obs.poses[seq] = pose;
    if (hooks.on_pump) hooks.on_pump();
  };

  ServiceSet services(dir, domain, true);
  if (hooks.on_services) hooks.on_services(services);
  if (hooks.attach) {
    // The services run already: the learning services must hear the requests and be heard
    // before the robot moves (a lock-step branch detector waits for the last reader, below).
    const auto wait = std::chrono::milliseconds(static_cast<int64_t>(std::min(o.timeout, 1e6) * 1000.0));
    if (!train_out.wait_for_matched(1, wait) || !cmd_out.wait_for_matched(1, wait) ||
        !look_out.wait_for_matched(1, wait) || !obs.wait_matched(wait))
      throw std::runtime_error("the model trainer, the situator or the Kohonen encoder is not on domain " +
                               std::to_string(domain));
    if (hooks.before_robot) hooks.before_robot();
  } else {
    const std::vector<ServiceCommand> commands = service_commands(o, seed, dir, ws_path, hooks.extra_services);
    auto start = [&](const std::string& name) {
      for (const ServiceCommand& c : commands)
        if (c.name == name) services.start(c.name, c.args);
    };
    start("model_trainer");
    start("situator");
    start("kohonen_encoder");
    // The learning services listen before the robot moves: nothing it senses is missed.
    if (!train_out.wait_for_matched(1, 20s) || !cmd_out.wait_for_matched(1, 20s) || !look_out.wait_for_matched(1, 20s)) {
      if (const std::string f = services.failure(); !f.empty()) throw std::runtime_error(f);
      throw std::runtime_error("the model trainer or the situator did not come up");
    }
    for (const auto& extra : hooks.extra_services) start(extra.first);
    if (hooks.before_robot) hooks.before_robot();
    // The branch detector holds the robot until the encoder and the experiment's truth listen to
    // its events, the simulator until the truth listens to /ground_truth.
    start("branch_detector");
    start("sensor_driver");
    start("world_simulator");
  }

  json trials = json::array();
  for (size_t k = 0; k < sizes.size(); ++k) {
    const uint32_t n = sizes[k];
    const uint32_t request = static_cast<uint32_t>(k + 1);
    obs.pump_until(services, [&] { return obs.inputs.size() >= n; });
    msgs::TrainRequest req{};
    req.id = request;
    req.samples = n;
    train_out.write(req);
    std::cerr << "  trial " << k + 1 << ": training on " << n << " samples\n";
    obs.pump_until(services, [&] { return obs.models.count(request) > 0; });
    const ModelInfo m = obs.models.at(request);
    wait_for_situator_model(obs, services, look_out, request, m.version);

    std::vector<learn_eval::Step> training;
    for (uint32_t i = 0; i < n; ++i) training.push_back({obs.inputs[i].p, obs.inputs[i].x});
    const Vec mean = learn_eval::mean_p(training);
    const learn_eval::Memoryless memoryless(training, kKeyUnits);

    json tests = json::array();
    std::vector<double> steps, mspe, base_mean, base_ml, one_step, ml_steps;
    int situated = 0;
    // The test travels follow one another from the first input after the training set, so
    // they are the same whatever the robot met while the model trained.
    uint32_t from_seq = obs.inputs[n - 1].seq + 1;
    for (int i = 0; i < o.tests; ++i) {
      const uint32_t episode = request * 1000 + static_cast<uint32_t>(i + 1);
      json tr = run_test(obs, services, cmd_out, look_out, episode, from_seq, m.version, o, mean, memoryless);
      from_seq = tr["end_seq"].get<uint32_t>() + 1;
      steps.push_back(tr["steps"].get<double>());
      if (!tr["memoryless_steps"].is_null()) ml_steps.push_back(tr["memoryless_steps"].get<double>());
      if (tr["situated"].get<bool>()) {
        ++situated;
        mspe.push_back(tr["mspe"]);
        base_mean.push_back(tr["mspe_mean_baseline"]);
        base_ml.push_back(tr["mspe_memoryless"]);
        one_step.push_back(tr["one_step_mse_after_situated"]);
      }
      tests.push_back(std::move(tr));
    }
    json trial{{"trial", k + 1},
               {"samples", m.samples},
               {"iterations", m.iterations},
               {"runs", m.runs},
               {"restarts", m.runs - 1},
               {"train_seconds", m.seconds},
               {"train_mode", m.mode},
               {"mse_per_output_unit", m.mse},
               {"model_version", m.version},
               {"tests", o.tests},
               {"situated_tests", situated},
               {"avg_steps_to_situate", mean_of(steps)},
               {"avg_steps_memoryless", mean_of(ml_steps)},
               {"mspe", mean_of(mspe)},
               {"mspe_mean_baseline", mean_of(base_mean)},
               {"mspe_memoryless", mean_of(base_ml)},
               {"one_step_mse_after_situated", mean_of(one_step)},
               {"test_travels", tests}};
    std::cerr << "  trial " << k + 1 << ": " << m.samples << " samples, " << m.runs << " runs, MSE "
              << m.mse << ", steps " << trial["avg_steps_to_situate"].get<double>() << ", MSPE "
              << trial["mspe"].get<double>() << " (mean " << trial["mspe_mean_baseline"].get<double>()
              << ", memoryless " << trial["mspe_memoryless"].get<double>() << ")\n";
    trials.push_back(std::move(trial));
  }
  json after;
  if (hooks.after_trials) after = hooks.after_trials(obs, services);
  const bool clean = services.stop();
  return json{{"seed", seed},
              {"sequence", sequence_json(obs)},  // the first samples are the training sets
              {"domain", domain},
              {"codebook_after", codebook_after},
              {"events", obs.inputs.size()},
              {"services_stopped_cleanly", hooks.attach ? json(nullptr) : json(clean)},
              {"trials", trials},
              {"after", after}};
}

namespace {

// "median [min, max]" of a trial field over the seeds.
struct Spread {
  double median = NAN, lo = NAN, hi = NAN, q1 = NAN, q3 = NAN;
  int n = 0;
};
Spread spread(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double pos = f * static_cast<double>(v.size() - 1);
    const size_t i = static_cast<size_t>(pos);
    const double frac = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
  };
  s.median = q(0.5);
  s.q1 = q(0.25);
  s.q3 = q(0.75);
  s.lo = v.front();
  s.hi = v.back();
  return s;
}

json summarize(const std::vector<json>& runs, const LearnOptions& o, const std::string& ws_name, std::ostream& md) {
  const std::vector<std::string> fields{"samples", "iterations", "restarts", "train_seconds", "mse_per_output_unit",
                                        "avg_steps_to_situate", "avg_steps_memoryless", "mspe", "mspe_mean_baseline",
                                        "mspe_memoryless", "one_step_mse_after_situated", "situated_tests"};
  size_t ntrials = 0;
  for (const json& r : runs) ntrials = std::max(ntrials, r["trials"].size());
  json out = json::array();
  md << "| trial | samples | iterations | restarts | train s | steps to situate (memoryless) | MSPE | MSPE mean baseline | "
        "MSPE memoryless | one-step MSE after situated | tests never situated | paper: samples / iterations / steps / MSPE |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < ntrials; ++k) {
    json row{{"trial", k + 1}};
    std::map<std::string, Spread> sp;
    for (const std::string& f : fields) {
      std::vector<double> v;
      for (const json& r : runs)
        if (k < r["trials"].size() && r["trials"][k][f].is_number()) v.push_back(r["trials"][k][f].get<double>());
      sp[f] = spread(v);
      row[f] = {{"median", sp[f].median}, {"q1", sp[f].q1}, {"q3", sp[f].q3}, {"min", sp[f].lo}, {"max", sp[f].hi},
                {"n", sp[f].n}};
    }
    auto cell = [&](const std::string& f, int prec) {
      const Spread& s = sp[f];
      return fixed(s.median, prec) + " [" + fixed(s.lo, prec) + ", " + fixed(s.hi, prec) + "]";
    };
    // The MSPE and steps are over the tests that situated: say how many did not.
    int never = 0, of = 0;
    for (const json& r : runs) {
      if (k >= r["trials"].size()) continue;
      const json& t = r["trials"][k];
      const int n = t.value("tests", o.tests);
      of += n;
      never += n - t.value("situated_tests", n);
    }
    row["never_situated"] = {{"tests", never}, {"of", of}};
    std::string paper = "-";
    if (k < std::size(kPaper))
      paper = std::to_string(kPaper[k].samples) + " / " + std::to_string(kPaper[k].iterations) + " / " +
              fixed(kPaper[k].steps, 1) + " / " + fixed(kPaper[k].mspe, 3);
    md << "| " << k + 1 << " | " << fixed(sp["samples"].median, 0) << " | " << cell("iterations", 0) << " | "
       << cell("restarts", 0) << " | " << cell("train_seconds", 2) << " | " << cell("avg_steps_to_situate", 1) << " ("
       << fixed(sp["avg_steps_memoryless"].median, 1) << ") | " << cell("mspe", 4) << " | " << cell("mspe_mean_baseline", 4)
       << " | " << cell("mspe_memoryless", 4) << " | " << cell("one_step_mse_after_situated", 4) << " | " << never
       << " of " << of << " | " << paper << " |\n";
    if (k < std::size(kPaper))
      row["paper"] = {{"samples", kPaper[k].samples}, {"iterations", kPaper[k].iterations},
                      {"avg_steps_to_situate", kPaper[k].steps}, {"mspe", kPaper[k].mspe}};
    out.push_back(std::move(row));
  }
  md << "\nmedian [min, max] over " << runs.size() << " seeds; workspace " << ws_name << ", " << o.train_mode << ", "
     << o.iterations << " iterations per run, at most " << o.max_runs << " runs, " << o.tests << " test travels of "
     << o.lookahead << " lookahead steps per trial; a test not situated within " << o.max_steps
     << " steps counts as " << o.max_steps << ".\n";
  return out;
}

}  // namespace

std::vector<std::string> paper_literal_sets() {
  return {"sensor_driver.profile.tie_margin=0",   "branch_detector.contact_distance=0",
          "branch_detector.stall_fraction=0",     "chaotic_planner.cost.tau_rule=full",
          "chaotic_planner.cost.motor_input=raw", "chaotic_planner.csd.past_tau=none",
          "chaotic_planner.replan=false",         "chaotic_planner.monitor=false",
          "chaotic_planner.max_replans=3",        "chaotic_planner.csd.iterations=2500",
          "chaotic_planner.cost.goal_context_weight=0", "branch_detector.opening_gap=0"};
}

void apply_recipe(LearnOptions& o) {
  if (o.paper_literal) {
    o.recipe = "paper";
    const std::vector<std::string> literal = paper_literal_sets();
    o.set.insert(o.set.begin(), literal.begin(), literal.end());
  }
  // The recipes of docs/LEARNING.md.
  if (o.recipe == "improved") {
    o.train_mode = "warmup_closed_loop";
    o.set.insert(o.set.begin(), {"model_trainer.train.stride=2", "model_trainer.train.adam=true",
                                 "model_trainer.train.learning_rate=0.01", "model_trainer.sizes.hidden=20",
                                 "model_trainer.sizes.c=6", "model_trainer.train.weight_decay=0.03"});
  } else if (o.recipe != "paper") {
    throw std::invalid_argument("--recipe: '" + o.recipe + "' is not paper or improved");
  }
}

void add_recipe_options(CLI::App& c, LearnOptions& o, const std::string& recipe_help) {
  CLI::Option* recipe = c.add_option("--recipe", o.recipe, recipe_help)->capture_default_str();
  std::string sets;
  for (const std::string& s : paper_literal_sets()) sets += (sets.empty() ? "" : " ") + s;
  c.add_flag("--paper-literal", o.paper_literal,
             "the paper's literal reading (docs/DEFAULTS.md): --recipe paper and the --set entries " + sets +
                 "; later --set entries win")
      ->excludes(recipe);
}

int run_learn(const LearnOptions& options) {
  LearnOptions o = options;
  apply_recipe(o);
  const std::string ws_path = workspace::resolve_workspace(o.workspace, workspace::default_search_dirs()).string();
  const workspace::Workspace ws = workspace::load_workspace(ws_path);  // fails early on a bad map
  parse_size_list(o.trials, "--trials", 2);
  if (o.tests < 1 || o.lookahead < 1 || o.max_steps < 3) throw std::invalid_argument("--tests, --lookahead >= 1, --max-steps >= 3");
  const std::vector<uint64_t> seeds = o.seeds.empty() ? std::vector<uint64_t>{o.seed} : parse_seed_range(o.seeds);
  const fs::path out(o.out);
  fs::create_directories(out);

  std::vector<json> runs;
  int failures = 0;
  for (uint64_t seed : seeds) {
    const fs::path dir = o.seeds.empty() ? out : out / ("seed-" + std::to_string(seed));
    fs::create_directories(dir);
    json run;
    try {
      const int domain = experiment_domain(o.domain);
      dds::Participant participant(static_cast<dds_domainid_t>(domain));
      run = learn::run_seed(o, seed, dir, ws_path, participant, domain);
    } catch (const std::exception& e) {
      std::cerr << "learn: seed " << seed << " failed: " << e.what() << " (logs in " << (dir / "logs").string() << ")\n";
      ++failures;
      continue;
    }
    run["workspace"] = ws.name;
    run["workspace_path"] = ws_path;
    run["options"] = {{"recipe", o.recipe}, {"set", o.set}, {"trials", o.trials},         {"tests", o.tests},         {"lookahead", o.lookahead},
                      {"max_steps", o.max_steps},   {"train_mode", o.train_mode}, {"iterations", o.iterations},
                      {"max_runs", o.max_runs},     {"noise_sigma", o.noise_sigma}, {"slip_sigma", o.slip_sigma}};
    const fs::path file = dir / "learning.json";
    std::ofstream(file) << run.dump(1) << "\n";
    std::cout << "wrote " << file.string() << "\n";
    if (o.plot) run_plot("learn_plot.py", {file.string(), dir.string()});
    runs.push_back(std::move(run));
  }
  if (runs.empty()) return kExitFailure;
  std::ostringstream md;
  md << "# Table 1 on " << ws.name << "\n\n";
  const json table = summarize(runs, o, ws.name, md);
  std::cout << "\n" << md.str();
  if (!o.seeds.empty()) {
    json summary{{"workspace", ws.name}, {"seeds", o.seeds}, {"failed_seeds", failures}, {"train_mode", o.train_mode},
                 {"table", table}};
    std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
    std::ofstream(out / "summary.md") << md.str();
    std::cout << "wrote " << (out / "summary.md").string() << "\n";
  }
  return failures == 0 ? 0 : kExitFailure;
}

void add_experiment_learn_command(CLI::App& experiment) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* c = experiment.add_subcommand(
      "learn", "the learning protocol of section 5.1 (Table 1) with every service as a process; write learning.json");
  c->add_option("--workspace", o->workspace, "workspace name (deploy/workspaces) or path (.yaml map_server, .txtpb)")->required();
  c->add_option("--seed", o->seed, "seed of everything random (wandering, noise, maps, weights, contexts)")->capture_default_str();
  c->add_option("--seeds", o->seeds, "A..B: run seeds A to B, one sub-folder each, and write summary.md/json");
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--trials", o->trials, "dataset sizes of the trials (paper: 49,102,193)")->capture_default_str();
  c->add_option("--tests", o->tests, "test travels per trial (paper: 10)")->capture_default_str();
  c->add_option("--lookahead", o->lookahead, "steps of the lookahead compared in each test (paper: 7)")->capture_default_str();
  c->add_option("--max-steps", o->max_steps, "open-loop steps after which a test counts as not situated")->capture_default_str();
  add_recipe_options(*c, *o, "improved (warm-up closed loop, overlapping windows, Adam, 20 hidden / 6 context "
                     "units, weight decay 0.03; docs/LEARNING.md) or paper (the paper's training of its 12 / 4 net)");
  c->add_option("--train-mode", o->train_mode, "closed_loop_free_c0 (paper), warmup_closed_loop, teacher_forced")
      ->capture_default_str();
  c->add_option("--iterations", o->iterations, "BPTT iterations per run (paper: 20000)")->capture_default_str();
  c->add_option("--max-runs", o->max_runs, "runs from fresh weights per training at most")->capture_default_str();
  c->add_option("--codebook-after", o->codebook_after, "profiles before the Kohonen map is trained (0: the first trial size)")
      ->capture_default_str();
  c->add_option("--noise", o->noise_sigma, "m, Gaussian range noise of the simulator")->capture_default_str();
  c->add_option("--slip", o->slip_sigma, "wheel slip fraction of the simulator")->capture_default_str();
  c->add_option("--domain", o->domain, "DDS domain (default: one of its own from the PID)");
  c->add_option("--timeout", o->timeout, "s of wall time per seed before giving up")->capture_default_str();
  c->add_option("--set", o->set, "service.param=value: a parameter for one service (repeatable), e.g. "
                 "kohonen_encoder.train.sigma1=1.5")->take_all();
  c->add_flag("!--no-plot", o->plot, "skip the figures");
  set_action(*c, [o] { return run_learn(*o); });
}

}  // namespace situated::tools
