// situated experiment attractor: Fig. 15 of the paper (section 6), measured.
//
// The model: a checkpoint (given, or the one a learning run of experiment learn leaves in
// state/trainer). The orbit: from p_0 (the first sensory input of the run's sequence) and an
// initial context uniform in [0, 1]^C, eq. (2) in closed loop (each prediction the next input)
// under a random binary motor program, `steps` steps, the first `drop` left out. The question:
// do the orbits from different initial contexts reach one invariant set? Measured in the whole
// context space by the mean nearest-neighbour distance between orbits, against the noise floor
// of one orbit's two halves (both normalised by the orbits' RMS radius), and by the correlation
// dimension. The environment's attractor: the noise-free chain of the three body kernels
// wandering under random decisions (the true graph's nodes it meets, and their sensory vectors
// under the run's codebook), compared with the sensory inputs the orbit predicts.
#include "experiment_attractor.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "attractor_eval.hpp"
#include "command.hpp"
#include "experiment_common.hpp"
#include "learn_session.hpp"
#include "plots.hpp"
#include "situated/core/random.hpp"
#include "situated/graph/probe.hpp"
#include "situated/kohonen_encoder/codebook_io.hpp"
#include "situated/kohonen_encoder/encoding.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/rnn/model.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::tools {

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace ae = attractor_eval;

namespace {

constexpr double kMinScale = 1e-6;         // context units: an orbit smaller than this is a point
constexpr double kMinFloor = 0.01;         // normalised distance: below it two sets count as the same
constexpr double kSameSetRatio = 2.0;      // between-orbit distance / noise floor at most this: one set
constexpr double kSyncTolerance = 1e-3;    // context units: orbits closer than this have converged
constexpr double kDistinctTolerance = 1e-4;  // context units: points closer are one state (periodic orbits)
constexpr double kMinClusterShare = 0.01;  // a p cluster with fewer of the orbit's steps is transient
constexpr int kMaxScansPerEvent = 2000;    // scans without an event: the environment's walk is stuck
constexpr int kSeriesEvery = 10;           // steps between the points of the convergence curve in the json

double r5(double v) { return std::isfinite(v) ? std::round(v * 1e5) / 1e5 : v; }

json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(r5(v(i)));
  return a;
}

json dimension_json(const ae::CorrelationDimension& d) {
  return {{"dimension", d.dimension}, {"r_lo", d.r_lo}, {"r_hi", d.r_hi}, {"fit_r2", d.fit_r2}, {"points", d.points},
          {"coincident_pairs", d.coincident_pairs}, {"r", d.r}, {"c", d.c}};
}

int distinct_states(const Eigen::Ref<const Eigen::MatrixXd>& pts) {
  return static_cast<int>(ae::leader_clusters(pts, kDistinctTolerance, 1).centres.cols());
}

// What the analysis reads from a learning.json.
struct Run {
  Eigen::VectorXd p0;
  std::string workspace;       // path (or name) of the workspace
  std::vector<std::string> set;  // the run's --set entries (the robot the chain must be)
  size_t events = 0;
};

Run read_run(const json& d, const std::string& where) {
  if (!d.contains("sequence") || d["sequence"].empty())
    throw std::runtime_error(where + ": no \"sequence\" (not a learning.json of experiment learn)");
  Run r;
  const json& p = d["sequence"].front().at("p");
  r.p0.resize(static_cast<Eigen::Index>(p.size()));
  for (size_t i = 0; i < p.size(); ++i) r.p0(static_cast<Eigen::Index>(i)) = p[i].get<double>();
  r.events = d["sequence"].size();
  r.workspace = d.value("workspace_path", d.value("workspace", std::string()));
  if (d.contains("options") && d["options"].contains("set")) r.set = d["options"]["set"].get<std::vector<std::string>>();
  return r;
}

// One closed-loop orbit of eq. (2).
struct Orbit {
  Eigen::VectorXd c0;
  Eigen::MatrixXd c;  // C x steps: c_1..c_steps
  Eigen::MatrixXd p;  // P x steps: p-hat_1..p-hat_steps
  int ones = 0;       // x = 1 steps taken
  int zeroed = 0;     // steps whose 1 became 0 at a predicted terminal point
};

Orbit closed_loop(const rnn::ForwardModel& model, const Eigen::VectorXd& p0, const Eigen::VectorXd& c0,
                  const std::vector<uint8_t>& program, int terminal_unit, double terminal_mid) {
  Orbit o;
  o.c0 = c0;
  const Eigen::Index n = static_cast<Eigen::Index>(program.size());
  o.c.resize(c0.size(), n);
  o.p.resize(p0.size(), n);
  Eigen::VectorXd p = p0, c = c0;
  for (Eigen::Index k = 0; k < n; ++k) {
    int x = program[static_cast<size_t>(k)];
    if (x == 1 && terminal_unit >= 0 && p(terminal_unit) > terminal_mid) {
      x = 0;
      ++o.zeroed;
    }
    o.ones += x;
    // eq. (2): (p-hat_{n+1}, c_{n+1}) = f(p_n, x_n, c_n), the prediction fed back as p_{n+1}.
    const rnn::StepOutput out = rnn::step(model, p, static_cast<double>(x), c);
    p = out.p;
    c = out.c;
    o.p.col(k) = p;
    o.c.col(k) = c;
  }
  return o;
}

// The environment's attractor: the noise-free chain wandering under random decisions.
struct Environment {
  std::vector<int> nodes;   // per event after the drop, the true node (-1: none within reach)
  Eigen::MatrixXd p;        // P x events after the drop: the sensory vector under the codebook
  int events = 0;           // events run (with the drop)
  bool stuck = false;
};

Environment walk_environment(const workspace::Workspace& ws, const graph::ChainConfig& cfg_in,
                             const graph::ProbeResult& probe, const kohonen_encoder::StoredCodebook& cb,
                             const kohonen_encoder::EncodingConfig& ec, uint64_t seed, int events, int drop,
                             double branch_probability) {
  graph::ChainConfig cfg = cfg_in;
  cfg.sim.range_finder.noise_sigma = 0.0;
  cfg.sim.range_finder.noise_proportional = 0.0;
  cfg.sim.range_finder.dropout_probability = 0.0;
  cfg.sim.slip_sigma = 0.0;
  cfg.detector.branch_probability = branch_probability;
  graph::ChainState state = ws.start ? graph::initial_chain_state(cfg, *ws.start, seed) : probe.node_states.front();
  graph::Chain chain(ws.world, cfg, state);
  Environment env;
  std::vector<Eigen::VectorXd> ps;
  for (int k = 0; k < events; ++k) {
    const std::optional<graph::ChainEvent> e = chain.run_to_event(kMaxScansPerEvent);
    if (!e) {
      env.stuck = true;
      break;
    }
    ++env.events;
    if (k < drop) continue;
    env.nodes.push_back(probe.graph.locate(e->pose).value_or(-1));
    const Eigen::VectorXd profile = Eigen::Map<const Eigen::VectorXf>(e->event.profile.data(),
                                                                      static_cast<Eigen::Index>(e->event.profile.size()))
                                        .cast<double>();
    ps.push_back(kohonen_encoder::encode(cb.codebook, profile, e->event.travel_distance,
                                         e->event.kind == branch_detector::EventKind::Terminal, ec)
                     .p);
  }
  env.p.resize(ps.empty() ? 0 : ps.front().size(), static_cast<Eigen::Index>(ps.size()));
  for (size_t i = 0; i < ps.size(); ++i) env.p.col(static_cast<Eigen::Index>(i)) = ps[i];
  return env;
}

// A random walk on the true graph's majority edges (terminal nodes take decision 0).
std::vector<int> walk_graph(const graph::Graph& g, int start, int steps, Rng& rng, double branch_probability) {
  std::vector<int> seq;
  int at = start;
  for (int k = 0; k < steps && at >= 0; ++k) {
    seq.push_back(at);
    const int x = g.nodes[static_cast<size_t>(at)].kind == graph::NodeKind::Terminal ? 0 : (rng.bernoulli(branch_probability) ? 1 : 0);
    const graph::Edge* e = g.edge(at, x);
    if (e == nullptr) e = g.edge(at, 1 - x);
    at = e ? e->to : -1;
  }
  return seq;
}

json node_counts_json(const std::vector<int>& nodes) {
  std::map<int, int> count;
  for (int n : nodes) ++count[n];
  int recurrent = 0;
  for (const auto& [n, c] : count) recurrent += (n >= 0 && c >= 2) ? 1 : 0;
  json visits = json::object();
  for (const auto& [n, c] : count) visits[std::to_string(n)] = c;
  return {{"distinct_nodes", std::count_if(count.begin(), count.end(), [](const auto& kv) { return kv.first >= 0; })},
          {"recurrent_nodes", recurrent},
          {"unlocated_events", count.count(-1) ? count.at(-1) : 0},
          {"visits", visits}};
}

struct Inputs {
  std::string checkpoint, codebook, sequence;
  json learning;  // the learning.json
  std::string where;
};

json analyse(const AttractorOptions& o, const Inputs& in, uint64_t seed) {
  if (o.steps < 4 || o.drop < 0 || o.drop > o.steps - 4) throw std::invalid_argument("--steps >= 4 and 0 <= --drop <= steps - 4");
  if (o.contexts < 2) throw std::invalid_argument("--contexts >= 2 (the orbits are compared with one another)");
  if (o.program != "independent" && o.program != "same")
    throw std::invalid_argument("--program: '" + o.program + "' is not independent or same");
  if (!(o.branch_probability >= 0.0 && o.branch_probability <= 1.0)) throw std::invalid_argument("--branch-probability in [0, 1]");
  const model_trainer::Checkpoint ckpt = model_trainer::load_checkpoint(in.checkpoint);
  const rnn::ForwardModel model = model_trainer::model_of(ckpt);
  const kohonen_encoder::StoredCodebook cb = kohonen_encoder::load_codebook(in.codebook);
  kohonen_encoder::EncodingConfig ec = kohonen_encoder::default_encoding_config();
  ec.address = cb.address;
  const int P = ckpt.sizes.p, C = ckpt.sizes.c;
  if (kohonen_encoder::sensory_units(cb.codebook, ec) != P)
    throw std::runtime_error(in.codebook + ": a codebook for " + std::to_string(kohonen_encoder::sensory_units(cb.codebook, ec)) +
                             " sensory units, the checkpoint " + in.checkpoint + " has " + std::to_string(P));
  for (int u : o.units)
    if (u < 0 || u >= C) throw std::invalid_argument("--units: " + std::to_string(u) + " is not a context unit of 0.." + std::to_string(C - 1));
  const Run run = read_run(in.learning, in.where);
  if (run.p0.size() != P) throw std::runtime_error(in.where + ": sequence p of " + std::to_string(run.p0.size()) + " units, the model has " + std::to_string(P));
  const int terminal_unit = (ec.terminal_flag && o.zero_at_terminal) ? P - 1 : -1;
  const double terminal_mid = 0.5 * (ec.address.lo + ec.address.hi);
  const int kept = o.steps - o.drop;

  // The orbits: one random context each, one random program each (or one for all).
  std::cerr << "attractor: " << o.contexts << " orbits of " << o.steps << " steps (" << o.program << " programs)\n";
  Rng rng(seed * 6151 + 17);
  auto draw_program = [&] {
    std::vector<uint8_t> x(static_cast<size_t>(o.steps));
    for (uint8_t& v : x) v = rng.bernoulli(o.branch_probability) ? 1 : 0;
    return x;
  };
  const std::vector<uint8_t> shared = draw_program();
  std::vector<Orbit> orbits;
  for (int k = 0; k < o.contexts; ++k) {
    Eigen::VectorXd c0(C);
    for (int i = 0; i < C; ++i) c0(i) = rng.uniform();
    const std::vector<uint8_t> prog = o.program == "same" ? shared : draw_program();
    orbits.push_back(closed_loop(model, run.p0, c0, prog, terminal_unit, terminal_mid));
  }

  // Per orbit: scale, the noise floor (its two halves), dimension, distinct states.
  const int half = kept / 2;
  json per = json::array();
  std::vector<double> scales, floors, dims;
  ae::CorrelationConfig cc = ae::correlation_config_defaults();
  for (int k = 0; k < o.contexts; ++k) {
    const Orbit& ob = orbits[static_cast<size_t>(k)];
    const Eigen::Ref<const Eigen::MatrixXd> tail = ob.c.rightCols(kept);
    const double scale = ae::rms_radius(tail);
    const ae::SetDistance halves = ae::set_distance(tail.leftCols(half), tail.rightCols(kept - half));
    const ae::CorrelationDimension d = ae::correlation_dimension(tail, cc);
    scales.push_back(scale);
    floors.push_back(halves.mean_nn / std::max(scale, kMinScale));
    dims.push_back(d.dimension);
    json orbit_units = json::array();
    for (int u : o.units) {
      json row = json::array();
      for (Eigen::Index n = 0; n < kept; ++n) row.push_back(r5(tail(u, n)));
      orbit_units.push_back(row);
    }
    per.push_back({{"context0", vec_json(ob.c0)},
                   {"ones", ob.ones},
                   {"zeroed_at_terminal", ob.zeroed},
                   {"scale", scale},
                   {"centroid", vec_json(tail.rowwise().mean())},
                   {"halves_mean_nn", halves.mean_nn},
                   {"halves_hausdorff", halves.hausdorff},
                   {"noise_floor", floors.back()},
                   {"distinct_states", distinct_states(tail)},
                   {"correlation", dimension_json(d)},
                   {"orbit", orbit_units}});
  }

  // Between orbits: first half of i against second half of j (the sizes and time gap of the floor).
  json pairs = json::array();
  std::vector<double> between, between_h;
  for (int i = 0; i < o.contexts; ++i)
    for (int j = i + 1; j < o.contexts; ++j) {
      const Eigen::Ref<const Eigen::MatrixXd> a = orbits[static_cast<size_t>(i)].c.rightCols(kept);
      const Eigen::Ref<const Eigen::MatrixXd> b = orbits[static_cast<size_t>(j)].c.rightCols(kept);
      const ae::SetDistance d = ae::set_distance(a.leftCols(half), b.rightCols(kept - half));
      const double s = std::max(0.5 * (scales[static_cast<size_t>(i)] + scales[static_cast<size_t>(j)]), kMinScale);
      between.push_back(d.mean_nn / s);
      between_h.push_back(d.hausdorff / s);
      pairs.push_back({{"i", i}, {"j", j}, {"mean_nn", d.mean_nn}, {"hausdorff", d.hausdorff}, {"normalised_mean_nn", between.back()},
                       {"normalised_hausdorff", between_h.back()}});
    }
  const double floor_med = median(floors);
  const double max_between = *std::max_element(between.begin(), between.end());
  const double ratio = max_between / std::max(floor_med, kMinFloor);
  const bool same_set = ratio <= kSameSetRatio;

  // The pooled orbits: dimension of the invariant set.
  Eigen::MatrixXd pooled_c(C, static_cast<Eigen::Index>(kept) * o.contexts), pooled_p(P, static_cast<Eigen::Index>(kept) * o.contexts);
  for (int k = 0; k < o.contexts; ++k) {
    pooled_c.middleCols(static_cast<Eigen::Index>(k) * kept, kept) = orbits[static_cast<size_t>(k)].c.rightCols(kept);
    pooled_p.middleCols(static_cast<Eigen::Index>(k) * kept, kept) = orbits[static_cast<size_t>(k)].p.rightCols(kept);
  }
  const ae::CorrelationDimension pooled_dim = ae::correlation_dimension(pooled_c, cc);

  json result{{"checkpoint", in.checkpoint},
              {"codebook", in.codebook},
              {"sequence", in.sequence},
              {"seed", seed},
              {"settings", {{"steps", o.steps}, {"drop", o.drop}, {"contexts", o.contexts}, {"program", o.program},
                            {"branch_probability", o.branch_probability}, {"zero_at_terminal", o.zero_at_terminal},
                            {"units", o.units}, {"context_init", "uniform [0, 1]"}, {"p0", vec_json(run.p0)},
                            {"correlation", {{"q_lo", cc.q_lo}, {"q_hi", cc.q_hi}, {"radii", cc.radii}, {"max_points", cc.max_points}}},
                            {"min_floor", kMinFloor}, {"same_set_ratio", kSameSetRatio}}},
              {"model", {{"p", P}, {"c", C}, {"hidden", ckpt.sizes.hidden}, {"mse_per_output_unit", ckpt.mse_per_output_unit},
                         {"samples", ckpt.samples}, {"train_mode", ckpt.train_mode}}},
              {"orbits", per},
              {"between", {{"pairs", pairs},
                           {"max_normalised_mean_nn", max_between},
                           {"median_normalised_mean_nn", median(between)},
                           {"max_normalised_hausdorff", *std::max_element(between_h.begin(), between_h.end())},
                           {"median_noise_floor", floor_med},
                           {"max_noise_floor", *std::max_element(floors.begin(), floors.end())},
                           {"ratio_to_floor", ratio},
                           {"same_invariant_set", same_set}}},
              {"pooled", {{"scale", ae::rms_radius(pooled_c)}, {"distinct_states", distinct_states(pooled_c)},
                          {"correlation", dimension_json(pooled_dim)}, {"median_orbit_dimension", median(dims)}}}};

  // The paper's condition: one program for all, do the orbits converge onto one another in time?
  if (o.program == "same") {
    json series = json::array();
    int converged = -1;
    for (int n = 0; n < o.steps; ++n) {
      double d = 0.0;
      for (int k = 1; k < o.contexts; ++k)
        d = std::max(d, (orbits[static_cast<size_t>(k)].c.col(n) - orbits[0].c.col(n)).norm());
      if (d >= kSyncTolerance) converged = -1;
      else if (converged < 0) converged = n + 1;
      if (n % kSeriesEvery == 0) series.push_back({{"step", n + 1}, {"max_distance", r5(d)}});
    }
    std::vector<double> final_d;
    for (int k = 1; k < o.contexts; ++k)
      final_d.push_back(ae::pointwise_distance(orbits[static_cast<size_t>(k)].c.rightCols(kept), orbits[0].c.rightCols(kept)));
    result["synchrony"] = {{"tolerance", kSyncTolerance}, {"converged_at_step", converged},
                           {"mean_pointwise_distance_after_drop", final_d}, {"series", series}};
  }

  // The environment: the true graph, the chain wandering under random decisions, p under the codebook.
  const fs::path ws_path = workspace::resolve_workspace(o.learn.workspace.empty() ? run.workspace : o.learn.workspace,
                                                        workspace::default_search_dirs());
  const workspace::Workspace ws = workspace::load_workspace(ws_path.string());
  // The robot of the run (its --set entries), and with --checkpoint the user's on top.
  std::vector<std::string> sets = run.set;
  if (!o.checkpoint.empty()) sets.insert(sets.end(), o.learn.set.begin(), o.learn.set.end());
  graph::ProbeConfig pc = graph::default_probe_config();
  pc.chain = chain_config_from_sets(sets);
  std::cerr << "attractor: probing the true graph of " << ws.name << "\n";
  const graph::ProbeResult probe = graph::probe(ws.world, ws.name, ws.start, pc);
  const int env_steps = o.env_steps > 0 ? o.env_steps : o.steps;
  std::cerr << "attractor: the environment wanders " << env_steps << " events\n";
  const Environment env = walk_environment(ws, pc.chain, probe, cb, ec, seed, env_steps, o.drop, o.branch_probability);
  if (env.p.cols() == 0) throw std::runtime_error("the environment's walk met no event after the drop");
  Rng grng(seed * 7907 + 3);
  const int gstart = [&] {
    for (int n : env.nodes)
      if (n >= 0) return n;
    return 0;
  }();
  std::vector<int> gwalk = walk_graph(probe.graph, gstart, env_steps, grng, o.branch_probability);
  gwalk.erase(gwalk.begin(), gwalk.begin() + std::min<long>(o.drop, static_cast<long>(gwalk.size())));

  // The true nodes' sensory vectors: the mean p of the walk's events at each node.
  std::map<int, std::pair<Eigen::VectorXd, int>> node_p;
  for (size_t i = 0; i < env.nodes.size(); ++i) {
    const int n = env.nodes[i];
    if (n < 0) continue;
    auto it = node_p.find(n);
    if (it == node_p.end()) node_p[n] = {env.p.col(static_cast<Eigen::Index>(i)), 1};
    else {
      it->second.first += env.p.col(static_cast<Eigen::Index>(i));
      ++it->second.second;
    }
  }
  Eigen::MatrixXd node_means(P, static_cast<Eigen::Index>(node_p.size()));
  json nodes = json::array();
  {
    Eigen::Index k = 0;
    for (const auto& [n, acc] : node_p) {
      node_means.col(k) = acc.first / acc.second;
      const graph::Node& gn = probe.graph.nodes[static_cast<size_t>(n)];
      nodes.push_back({{"node", n}, {"kind", gn.kind == graph::NodeKind::Terminal ? "terminal" : "branch"}, {"visits", acc.second},
                       {"p", vec_json(node_means.col(k))}});
      ++k;
    }
  }
  // p-space radius: half the spacing of the lattice addresses (one Kohonen node from the next).
  const double radius = 0.5 * (ec.address.hi - ec.address.lo) / (cb.codebook.shape.side - 1);
  const ae::Clusters env_clusters = ae::leader_clusters(env.p, radius);
  const ae::Clusters orbit_clusters = ae::leader_clusters(pooled_p, radius);
  const int min_count = static_cast<int>(std::ceil(kMinClusterShare * static_cast<double>(pooled_p.cols())));
  std::vector<Eigen::Index> big;
  for (size_t k = 0; k < orbit_clusters.counts.size(); ++k)
    if (orbit_clusters.counts[k] >= min_count) big.push_back(static_cast<Eigen::Index>(k));
  Eigen::MatrixXd big_centres(P, static_cast<Eigen::Index>(big.size()));
  json orbit_cl = json::array();
  for (size_t k = 0; k < big.size(); ++k) {
    big_centres.col(static_cast<Eigen::Index>(k)) = orbit_clusters.centres.col(big[k]);
    orbit_cl.push_back({{"share", static_cast<double>(orbit_clusters.counts[static_cast<size_t>(big[k])]) / static_cast<double>(pooled_p.cols())},
                        {"p", vec_json(orbit_clusters.centres.col(big[k]))}});
  }
  const ae::SetDistance p_dist = ae::set_distance(pooled_p, env.p);
  json environment = node_counts_json(env.nodes);
  environment["events"] = env.events;
  environment["stuck"] = env.stuck;
  environment["graph_nodes"] = probe.graph.size();
  environment["graph_edges"] = probe.graph.edges.size();
  environment["graph_agreement"] = probe.stats.agreement();
  environment["p_clusters"] = env_clusters.centres.cols();
  environment["nodes"] = nodes;
  environment["graph_walk"] = node_counts_json(gwalk);
  environment["graph_walk"].erase("visits");
  result["environment"] = environment;
  result["comparison"] = {
      {"radius", radius},
      {"orbit_p_clusters", orbit_clusters.centres.cols()},
      {"orbit_p_clusters_recurrent", big.size()},
      {"orbit_clusters", orbit_cl},
      {"env_p_clusters", env_clusters.centres.cols()},
      {"env_recurrent_nodes", environment["recurrent_nodes"]},
      {"share_orbit_steps_near_true_p", ae::share_near(pooled_p, env.p, radius)},
      {"share_orbit_steps_near_true_node_p", ae::share_near(pooled_p, node_means, radius)},
      {"share_true_nodes_visited_by_orbit", ae::share_near(node_means, pooled_p, radius)},
      {"share_orbit_clusters_matching_a_true_node", big.empty() ? 0.0 : ae::share_near(big_centres, node_means, radius)},
      {"share_env_steps_near_orbit_p", ae::share_near(env.p, pooled_p, radius)},
      {"mean_nn_orbit_to_true_p", p_dist.mean_nn_ab},
      {"mean_nn_true_to_orbit_p", p_dist.mean_nn_ba}};
  result["workspace"] = ws.name;
  result["workspace_path"] = ws_path.string();
  result["graph_probe"] = graph::to_json(pc);
  return result;
}

void print_row(std::ostream& md, const std::string& label, const json& r) {
  const json& b = r["between"];
  const json& c = r["comparison"];
  md << "| " << label << " | " << fixed(b["max_normalised_mean_nn"].get<double>(), 4) << " | "
     << fixed(b["median_noise_floor"].get<double>(), 4) << " | " << fixed(b["ratio_to_floor"].get<double>(), 2) << " | "
     << (b["same_invariant_set"].get<bool>() ? "yes" : "no") << " | "
     << fixed(r["pooled"]["correlation"]["dimension"].get<double>(), 2) << " [" << fixed(r["pooled"]["correlation"]["r_lo"].get<double>(), 4)
     << ", " << fixed(r["pooled"]["correlation"]["r_hi"].get<double>(), 4) << "] | " << r["pooled"]["distinct_states"] << " | "
     << c["orbit_p_clusters_recurrent"] << " | " << r["environment"]["recurrent_nodes"] << " | " << c["env_p_clusters"] << " | "
     << fixed(c["share_orbit_steps_near_true_p"].get<double>(), 3) << " | " << fixed(c["share_true_nodes_visited_by_orbit"].get<double>(), 3)
     << " |";
  if (r.contains("synchrony")) md << " " << r["synchrony"]["converged_at_step"] << " |";
  md << "\n";
}

void print_header(std::ostream& md, bool same) {
  md << "| run | between-orbit distance (max, /scale) | noise floor (median) | ratio | same set | correlation dim [r range] | "
        "distinct context states | orbit p clusters (>=1%) | true recurrent nodes | true p clusters | orbit steps near a true p | "
        "true nodes visited |"
     << (same ? " converged at step |" : "") << "\n|---|---|---|---|---|---|---|---|---|---|---|---|" << (same ? "---|" : "") << "\n";
}

json finish(const AttractorOptions& o, json r, const fs::path& dir) {
  const fs::path file = dir / "attractor.json";
  std::ofstream(file) << r.dump(1) << "\n";
  std::cout << "wrote " << file.string() << "\n";
  if (o.plot && run_plot("attractor_plot.py", {file.string(), dir.string()}))
    std::cout << "wrote " << (dir / "attractor_fig15.png").string() << ", " << (dir / "attractor_measures.png").string() << "\n";
  return r;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace

int run_attractor(const AttractorOptions& options) {
  AttractorOptions o = options;
  const fs::path out(o.learn.out);
  fs::create_directories(out);
  std::vector<json> results;
  std::vector<std::string> labels;
  if (!o.checkpoint.empty()) {
    if (o.sequence.empty()) throw std::invalid_argument("--checkpoint needs --sequence (the run's learning.json)");
    Inputs in{o.checkpoint, o.codebook, o.sequence, read_json(o.sequence), o.sequence};
    if (in.codebook.empty()) in.codebook = (fs::path(o.checkpoint).parent_path().parent_path() / "encoder" / "codebook.bin").string();
    results.push_back(finish(o, analyse(o, in, o.learn.seed), out));
    labels.push_back(fs::path(o.checkpoint).string());
  } else {
    if (o.learn.workspace.empty()) throw std::invalid_argument("--workspace (to learn) or --checkpoint and --sequence");
    apply_recipe(o.learn);
    const std::string ws_path = workspace::resolve_workspace(o.learn.workspace, workspace::default_search_dirs()).string();
    const workspace::Workspace ws = workspace::load_workspace(ws_path);
    parse_size_list(o.learn.trials, "--trials", 2);
    const std::vector<uint64_t> seeds = o.learn.seeds.empty() ? std::vector<uint64_t>{o.learn.seed} : parse_seed_range(o.learn.seeds);
    int failures = 0;
    for (uint64_t seed : seeds) {
      const fs::path dir = o.learn.seeds.empty() ? out : out / ("seed-" + std::to_string(seed));
      fs::create_directories(dir);
      json run;
      try {
        const int domain = experiment_domain(o.learn.domain);
        dds::Participant participant(static_cast<dds_domainid_t>(domain));
        run = learn::run_seed(o.learn, seed, dir, ws_path, participant, domain);
      } catch (const std::exception& e) {
        std::cerr << "attractor: seed " << seed << " failed to learn: " << e.what() << " (logs in " << (dir / "logs").string() << ")\n";
        ++failures;
        continue;
      }
      run["workspace"] = ws.name;
      run["workspace_path"] = ws_path;
      run["options"] = {{"recipe", o.learn.recipe}, {"set", o.learn.set}, {"trials", o.learn.trials}, {"tests", o.learn.tests},
                        {"train_mode", o.learn.train_mode}, {"iterations", o.learn.iterations}, {"max_runs", o.learn.max_runs}};
      const fs::path learning = dir / "learning.json";
      std::ofstream(learning) << run.dump(1) << "\n";
      std::cout << "wrote " << learning.string() << "\n";
      Inputs in{(dir / "state" / "trainer" / "model.ckpt").string(), (dir / "state" / "encoder" / "codebook.bin").string(),
                learning.string(), run, learning.string()};
      json r = analyse(o, in, seed);
      json learned = json::array();
      for (const json& t : run["trials"])
        learned.push_back({{"samples", t["samples"]}, {"mse_per_output_unit", t["mse_per_output_unit"]},
                           {"avg_steps_to_situate", t["avg_steps_to_situate"]}, {"mspe", t["mspe"]}});
      r["learning"] = learned;
      results.push_back(finish(o, r, dir));
      labels.push_back(ws.name + " seed " + std::to_string(seed));
    }
    if (results.empty()) return kExitFailure;
    if (failures > 0) std::cerr << "attractor: " << failures << " seed(s) failed\n";
  }
  std::ostringstream md;
  md << "# Attractor (" << o.program << " programs, " << o.contexts << " contexts, " << o.steps << " steps, first " << o.drop
     << " dropped)\n\n";
  print_header(md, o.program == "same");
  for (size_t i = 0; i < results.size(); ++i) print_row(md, labels[i], results[i]);
  std::cout << "\n" << md.str();
  if (!o.learn.seeds.empty() && o.checkpoint.empty()) {
    std::ofstream(out / "summary.md") << md.str();
    json s = json::array();
    for (size_t i = 0; i < results.size(); ++i)
      s.push_back({{"run", labels[i]}, {"between", results[i]["between"]}, {"pooled", results[i]["pooled"]},
                   {"comparison", results[i]["comparison"]}});
    std::ofstream(out / "summary.json") << s.dump(1) << "\n";
    std::cout << "wrote " << (out / "summary.md").string() << "\n";
  }
  return 0;
}

void add_experiment_attractor_command(CLI::App& experiment) {
  auto o = std::make_shared<AttractorOptions>();
  o->learn.trials = "193";
  o->learn.recipe = "improved";
  o->learn.out = "runs/attractor";
  CLI::App* c = experiment.add_subcommand(
      "attractor", "learn (or take a checkpoint), run the RNN in closed loop under a random motor program from several "
                   "initial contexts, measure whether the context orbits reach one invariant set (Fig. 15) and compare "
                   "it with the true graph's attractor; write attractor.json and figures");
  c->add_option("--workspace", o->learn.workspace, "workspace name or path (to learn; with --checkpoint: overrides learning.json's)");
  c->add_option("--seed", o->learn.seed, "seed of everything random (learning, contexts, programs, the environment's walk)")
      ->capture_default_str();
  c->add_option("--seeds", o->learn.seeds, "A..B: learn and analyse seeds A to B, one sub-folder each, and a summary");
  c->add_option("--out", o->learn.out, "output directory")->capture_default_str();
  c->add_option("--checkpoint", o->checkpoint, "model.ckpt of a learning run (state/trainer/model.ckpt): skip learning")
      ->check(CLI::ExistingFile);
  c->add_option("--sequence", o->sequence, "learning.json of the same run (with --checkpoint)")->check(CLI::ExistingFile);
  c->add_option("--codebook", o->codebook, "codebook.bin of the same run (default: ../encoder/codebook.bin beside the checkpoint)")
      ->check(CLI::ExistingFile);
  c->add_option("--steps", o->steps, "closed-loop steps per orbit (paper: 2000)")->capture_default_str();
  c->add_option("--drop", o->drop, "first steps left out (paper: 100)")->capture_default_str();
  c->add_option("--contexts", o->contexts, "initial contexts, uniform in [0, 1]")->capture_default_str();
  c->add_option("--program", o->program, "independent (a random program per context) or same (one for all: do the orbits "
                                         "converge onto one another?)")->capture_default_str();
  c->add_option("--branch-probability", o->branch_probability, "p(x = 1) of the random programs")->capture_default_str();
  c->add_flag("!--random-at-terminal", o->zero_at_terminal, "keep a 1 of the program where the prediction is a terminal point "
                                                             "(default: 0 there, as the robot's programs)");
  c->add_option("--units", o->units, "the two context units of the figure")->expected(2)->capture_default_str();
  c->add_option("--env-steps", o->env_steps, "events of the environment's random walk (0: --steps)")->capture_default_str();
  c->add_option("--trials", o->learn.trials, "learning trials (dataset sizes)")->capture_default_str();
  c->add_option("--tests", o->learn.tests, "test travels per learning trial")->capture_default_str();
  c->add_option("--iterations", o->learn.iterations, "BPTT iterations per run")->capture_default_str();
  add_recipe_options(*c, o->learn, "training recipe: paper or improved");
  c->add_option("--set", o->learn.set, "service.param=value for one service (repeatable)")->take_all();
  c->add_option("--domain", o->learn.domain, "DDS domain (default: one of its own)");
  c->add_option("--timeout", o->learn.timeout, "s of wall time per seed")->capture_default_str();
  c->add_flag("!--no-plot", o->plot, "skip the figures");
  set_action(*c, [o] {
    o->learn.plot = false;
    return run_attractor(*o);
  });
}

}  // namespace situated::tools
