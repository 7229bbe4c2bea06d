// situated_bench_train: training speed of situated_rnn against libtorch, same work.
//
// The paper's training (Tani 1996, section 4.1 and 5.1): the 10-12-9 net of logistic units,
// 193 samples of a sensory-motor sequence, 15-sample windows each with a learned initial context
// c0, closed loop (kClosedLoopFreeC0), J of eq. (3), BPTT, gradient descent with momentum on the
// gradient clipped to a global L2 norm; 40,000 iterations. The sequence is a seeded walk of a
// synthetic finite-state environment (train_data.hpp).
//
// Measured, in one run, on one thread each:
//  * situated_rnn's train() (float, its default precision);
//  * the same network, data, windows, initial weights and c0s, learning rate, momentum, clipping
//    and iterations in libtorch written the natural way (torch_peer.cpp), float32;
//  * the gradient of J at the same weights and c0s from both: situated's loss_and_gradient()
//    (double) and its float training kernel against libtorch in double and float32.
//
// Prints a table on stdout (progress on stderr) and, with --json FILE, the numbers as JSON.
// Also checks that both run the same descent: a few steps in double from the same state end at
// the same parameters.
//
// Exit status: 0; 1 when the gradients or the descents disagree, or on a runtime error; 2 on bad
// arguments; 3 when libtorch is unavailable and --require-libtorch was given.
#include "torch_peer.hpp"
#include "train_data.hpp"

#include "situated/core/random.hpp"
#include "situated/rnn/dataset.hpp"
#include "situated/rnn/detail/bptt.hpp"
#include "situated/rnn/model.hpp"
#include "situated/rnn/train.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace situated::bench_train {
namespace {

using json = nlohmann::json;

constexpr double kTargetSeconds = 0.35;      // situated's train(), for kTargetIterations
constexpr double kTargetSpeedup = 100.0;     // libtorch_seconds / seconds
constexpr int kTargetIterations = 40000;     // the run the targets are stated for
constexpr double kFloatTolerance = 1e-4;     // max |g_a - g_b| / max |g|, float
constexpr double kDoubleTolerance = 1e-9;    // same, double
constexpr int kDescentCheckIterations = 10;   // steps of the descent compared in double

struct Options {
  int iterations = kTargetIterations;
  int torch_iterations = 0;  // 0: as many as --iterations
  std::string json_path;
  bool require_libtorch = false;
  bool no_libtorch = false;
  int samples = 193;
  int states = 10;
  int classes = 5;
  std::uint64_t env_seed = 7;
  std::uint64_t walk_seed = 11;
  std::uint64_t seed = 1;  // initial weights
  int hidden = 0;          // hidden units (0: the paper's 12)
  int context = 0;         // context units (0: the paper's 4)
};

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string m = line.substr(colon + 1);
        m.erase(0, m.find_first_not_of(" \t"));
        return m;
      }
    }
  }
  return "unknown";
}

// What `nproc` prints: the CPUs this process may run on.
int nproc() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return static_cast<int>(std::thread::hardware_concurrency());
  return CPU_COUNT(&set);
}

std::vector<double> load_average() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> v(3, -1.0);
  in >> v[0] >> v[1] >> v[2];
  return v;
}

// The windows as the libtorch peer sees them: batch row b is window b, T steps (the longest
// window's), masked past a shorter window's end.
PeerProblem make_problem(const rnn::Dataset& data, const rnn::TrainedModel& start,
                         const rnn::TrainConfig& cfg) {
  const rnn::Sizes& s = start.model.sizes();
  PeerProblem pr;
  pr.p = s.p;
  pr.c = s.c;
  pr.hidden = s.hidden;
  pr.windows = static_cast<int>(start.windows.size());
  Eigen::Index longest = 0;
  for (const rnn::Window& w : start.windows) longest = std::max(longest, w.length);
  pr.steps = static_cast<int>(longest - 1);
  const std::size_t nb = start.windows.size(), np = static_cast<std::size_t>(s.p);
  const std::size_t steps = static_cast<std::size_t>(pr.steps);
  pr.p0.assign(nb * np, 0.0);
  pr.x.assign(steps * nb, 0.0);
  pr.target.assign(steps * nb * np, 0.0);
  pr.mask.assign(steps * nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    const rnn::Window& w = start.windows[b];
    for (std::size_t i = 0; i < np; ++i)
      pr.p0[b * np + i] = data.p(static_cast<Eigen::Index>(i), w.start);
    for (std::size_t t = 0; t < steps; ++t) {
      const Eigen::Index ti = static_cast<Eigen::Index>(t);
      if (ti >= w.length - 1) continue;
      pr.x[t * nb + b] = data.x(w.start + ti);
      pr.mask[t * nb + b] = 1.0;
      for (std::size_t i = 0; i < np; ++i)
        pr.target[(t * nb + b) * np + i] = data.p(static_cast<Eigen::Index>(i), w.start + ti + 1);
    }
  }
  const Eigen::VectorXd& theta = start.model.params();
  pr.theta.assign(theta.data(), theta.data() + theta.size());
  pr.c0.assign(start.c0.data(), start.c0.data() + start.c0.size());
  pr.learning_rate = cfg.learning_rate;
  pr.momentum = cfg.momentum;
  pr.clip_norm = cfg.clip_norm;
  return pr;
}

// The gradient of situated's float training kernel (the one train() runs; detail::Bptt is not
// a public API, but it is the code being benchmarked), at the given weights and c0s.
std::vector<double> situated_float_gradient(const rnn::TrainedModel& m, const rnn::Dataset& data,
                                            double& loss) {
  std::vector<rnn::detail::WindowPlan> plan;
  for (const rnn::Window& w : m.windows)
    plan.push_back(rnn::detail::WindowPlan{w.start, static_cast<int>(w.length), 1});  // closed loop after p_0
  const Eigen::VectorXf theta = m.model.params().cast<float>();
  const Eigen::MatrixXf c0 = m.c0.cast<float>();
  Eigen::VectorXf g_theta(theta.size());
  Eigen::MatrixXf g_c0(m.c0.rows(), m.c0.cols());
  if (m.model.sizes() == rnn::sizes_defaults()) {  // train() runs the fixed-size kernel for these
    rnn::detail::Bptt<float, 5, 4, 12> kernel(m.model.sizes(), data, plan);
    loss = static_cast<double>(kernel.loss_and_gradient(theta, c0, g_theta, g_c0));
  } else {
    rnn::detail::Bptt<float> kernel(m.model.sizes(), data, plan);
    loss = static_cast<double>(kernel.loss_and_gradient(theta, c0, g_theta, g_c0));
  }
  std::vector<double> g(g_theta.data(), g_theta.data() + g_theta.size());
  for (Eigen::Index i = 0; i < g_c0.size(); ++i) g.push_back(static_cast<double>(g_c0.data()[i]));
  return g;
}

struct Diff {
  double max_abs = 0.0;
  double max_rel = 0.0;  // max_abs / max |reference|
};

Diff compare(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& reference) {
  if (a.size() != b.size() || a.size() != reference.size())
    throw std::runtime_error("gradient vectors of different sizes");
  Diff d;
  double scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d.max_abs = std::max(d.max_abs, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(reference[i]));
  }
  d.max_rel = scale > 0.0 ? d.max_abs / scale : d.max_abs;
  return d;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Gradient of J at one state from all four implementations, and their differences. `agree`:
// every double comparison within kDoubleTolerance and, when judge_float, every float one within
// kFloatTolerance.
struct GradientCheck {
  json j;
  bool agree = true;
};

GradientCheck check_gradients(const rnn::TrainedModel& state, const rnn::Dataset& data,
                              const rnn::TrainConfig& cfg, bool with_torch, bool judge_float) {
  GradientCheck out;
  Rng rng(cfg.seed);
  const rnn::LossGradient sd = rnn::loss_and_gradient(state, data, cfg, rng);
  const std::vector<double> g_sd(sd.gradient.data(), sd.gradient.data() + sd.gradient.size());
  double loss_sf = 0.0;
  const std::vector<double> g_sf = situated_float_gradient(state, data, loss_sf);
  json loss{{"situated_double", sd.loss}, {"situated_float", loss_sf}};
  json abs_diff, rel_diff;
  enum Kind { kFloatPair, kDoublePair };
  auto record = [&](const char* name, const std::vector<double>& a, const std::vector<double>& b, Kind kind) {
    const Diff d = compare(a, b, g_sd);
    abs_diff[name] = d.max_abs;
    rel_diff[name] = d.max_rel;
    const bool judged = kind == kDoublePair || judge_float;
    if (judged && !(d.max_rel < (kind == kDoublePair ? kDoubleTolerance : kFloatTolerance))) out.agree = false;
  };
  record("situated_float_vs_situated_double", g_sf, g_sd, kFloatPair);
  if (with_torch) {
    const PeerProblem pr = make_problem(data, state, cfg);
    const PeerGradient td = peer_gradient(pr, true);
    const PeerGradient tf = peer_gradient(pr, false);
    loss["libtorch_double"] = td.loss;
    loss["libtorch_float"] = tf.loss;
    record("double", g_sd, td.gradient, kDoublePair);
    record("float", g_sf, tf.gradient, kFloatPair);
    record("libtorch_float_vs_situated_double", tf.gradient, g_sd, kFloatPair);
    const double loss_rel = std::abs(td.loss - sd.loss) / std::max(std::abs(sd.loss), 1e-300);
    loss["double_rel_diff"] = loss_rel;
    if (!(loss_rel < kDoubleTolerance)) out.agree = false;
  }
  out.j = json{{"parameters", static_cast<std::int64_t>(g_sd.size())},
               {"gradient_max_abs", max_abs(g_sd)},
               {"loss", loss},
               {"gradient_max_abs_diff", abs_diff},
               {"gradient_max_rel_diff", rel_diff}};
  return out;
}

// The descent itself, in double (where rounding does not hide a difference): a few iterations
// of train() and of the libtorch loop from the same state, and how far apart they end.
json check_descent(const rnn::TrainedModel& start, const rnn::Dataset& data, rnn::TrainConfig cfg,
                   int iterations, double clip_norm) {
  cfg.iterations = iterations;
  cfg.clip_norm = clip_norm;
  cfg.precision = rnn::Precision::kDouble;
  const rnn::TrainResult sd = rnn::train(start, data, cfg);
  const PeerTraining td = peer_train(make_problem(data, start, cfg), iterations, 0, true);
  std::vector<double> z(sd.trained.model.params().data(),
                        sd.trained.model.params().data() + sd.trained.model.params().size());
  z.insert(z.end(), sd.trained.c0.data(), sd.trained.c0.data() + sd.trained.c0.size());
  std::vector<double> z0(start.model.params().data(), start.model.params().data() + start.model.params().size());
  z0.insert(z0.end(), start.c0.data(), start.c0.data() + start.c0.size());
  std::vector<double> step(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) step[i] = z[i] - z0[i];
  const Diff d = compare(z, td.final_parameters, step);
  return json{{"iterations", iterations},
              {"precision", "double"},
              {"clip_norm", clip_norm},
              {"situated_loss", sd.loss},
              {"libtorch_loss", td.loss},
              {"parameter_max_abs_diff", d.max_abs},
              {"parameter_max_rel_diff_to_max_change", d.max_rel}};
}

// J after `iteration` steps from a training history (J before step `iteration`), if recorded.
std::optional<double> history_loss(const rnn::TrainResult& r, int iteration) {
  for (const rnn::TrainRecord& h : r.history)
    if (h.iteration == iteration) return h.loss;
  if (iteration == r.iterations) return r.loss;
  return std::nullopt;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

int run(const Options& o) {
  rnn::Sizes sizes = rnn::sizes_defaults();  // the paper's 10-12-9, unless --hidden / --context
  if (o.hidden > 0) sizes.hidden = o.hidden;
  if (o.context > 0) sizes.c = o.context;
  rnn::TrainConfig cfg = rnn::train_config_defaults();
  cfg.mode = rnn::TrainMode::kClosedLoopFreeC0;
  cfg.iterations = o.iterations;
  cfg.seed = o.seed;
  cfg.precision = rnn::Precision::kFloat;
  const int report_every = 100;
  cfg.report_every = report_every;

  const FsmEnv env = make_fsm(o.states, sizes.p, o.classes, o.env_seed);
  const rnn::Dataset data = walk(env, o.samples, o.walk_seed);
  const rnn::TrainedModel start = rnn::initial_model(sizes, data, cfg);
  const int windows = static_cast<int>(start.windows.size());
  Eigen::Index longest = 0, predictions = 0;
  for (const rnn::Window& w : start.windows) {
    longest = std::max(longest, w.length);
    predictions += w.length - 1;
  }
  const std::int64_t steps = longest - 1;

  const bool torch = peer_available() && !o.no_libtorch;
  if (!peer_available()) {
    std::cerr << "bench train: " << peer_description() << '\n';
    if (o.require_libtorch) return 3;
  }
  if (torch) peer_single_thread();
  const int torch_iterations = o.torch_iterations > 0 ? std::min(o.torch_iterations, o.iterations) : o.iterations;

  // Matrix products per iteration, 2 flops per multiply-add, T steps x B windows = the columns
  // both implementations compute (steps past a short window's end included):
  //   forward, per step:  W1 [p; x; c]  (H x I times I x B)  and  W2 h  (O x H times H x B)
  //   backward, per step: W2^T delta2  (H x O times O x B)  and  W1^T delta1  (I x H times H x B)
  //   weight gradients:   delta1 [p; x; c]^T  and  delta2 h^T  over all T B columns
  //   => 3 x 2 T B H (I + O),  I = P+1+C, O = P+C.
  // Not counted: biases, sigmoids, the error, bias gradients, clipping and the update.
  const std::int64_t in_units = rnn::input_units(sizes), out_units = rnn::output_units(sizes);
  const std::int64_t flop_per_iteration = 6 * steps * windows * sizes.hidden * (in_units + out_units);
  const double flop = static_cast<double>(flop_per_iteration);

  const std::vector<double> load_start = load_average();
  std::cerr << "bench train: situated_rnn train(), " << o.iterations << " iterations...\n";
  const double cpu0 = process_cpu_seconds();
  const rnn::TrainResult sr = rnn::train(start, data, cfg);
  const double situated_cpu = process_cpu_seconds() - cpu0;
  const double seconds = sr.seconds;

  PeerTraining tr;
  if (torch) {
    std::cerr << "bench train: libtorch, " << torch_iterations << " iterations (one thread)...\n";
    tr = peer_train(make_problem(data, start, cfg), torch_iterations, report_every);
  }
  const std::vector<double> load_end = load_average();
  const bool extrapolated = torch && torch_iterations < o.iterations;
  const double libtorch_seconds =
      torch ? tr.seconds * static_cast<double>(o.iterations) / static_cast<double>(torch_iterations) : 0.0;
  const double speedup = torch && seconds > 0.0 ? libtorch_seconds / seconds : 0.0;
  const double libtorch_cpu_seconds =  // extrapolated like libtorch_seconds
      torch ? tr.cpu_seconds * static_cast<double>(o.iterations) / static_cast<double>(torch_iterations) : 0.0;

  std::cerr << "bench train: gradients at the initial weights...\n";
  const GradientCheck at_start = check_gradients(start, data, cfg, torch, true);
  const GradientCheck at_trained = check_gradients(sr.trained, data, cfg, torch, false);
  json descent;
  if (torch) {
    std::cerr << "bench train: the descent in double, both...\n";
    const int n = std::min(o.iterations, kDescentCheckIterations);
    descent = json{{"clipped", check_descent(start, data, cfg, n, cfg.clip_norm)},
                   {"unclipped", check_descent(start, data, cfg, n, 0.0)}};
  }

  const double seconds_for_target = seconds * kTargetIterations / std::max(o.iterations, 1);
  const bool meets = torch && seconds_for_target < kTargetSeconds && speedup >= kTargetSpeedup;
  const double per_unit = 2.0 / (static_cast<double>(predictions) * sizes.p);

  json out;
  out["benchmark"] = "situated bench train";
  out["net"] = std::to_string(in_units) + "-" + std::to_string(sizes.hidden) + "-" + std::to_string(out_units);
  out["mode"] = "kClosedLoopFreeC0";
  out["samples"] = o.samples;
  out["windows"] = windows;
  out["steps_per_window"] = steps;
  out["window"] = cfg.window;
  out["predictions"] = predictions;
  out["iterations"] = o.iterations;
  out["data"] = {{"generator", "finite-state walk (bench/train/train_data.hpp)"},
                 {"states", o.states}, {"classes", o.classes},
                 {"env_seed", o.env_seed}, {"walk_seed", o.walk_seed}};
  out["config"] = {{"learning_rate", cfg.learning_rate}, {"momentum", cfg.momentum},
                   {"clip_norm", cfg.clip_norm}, {"init_scale", cfg.init_scale},
                   {"c0_init", cfg.c0_init}, {"seed", cfg.seed}, {"precision", "float"}};
  out["seconds"] = seconds;
  out["cpu_seconds"] = situated_cpu;
  out["iterations_per_second"] = seconds > 0.0 ? o.iterations / seconds : 0.0;
  out["flop_per_iteration"] = flop_per_iteration;
  out["flop_formula"] =
      "6 T B H (I + O): 2 flops per multiply-add; forward W1*in, W2*h and backward W2^T*d2, W1^T*d1 "
      "per step, weight gradients d1*in^T, d2*h^T over all steps; T steps, B windows, H hidden, "
      "I = P+1+C inputs, O = P+C outputs; biases, sigmoids and the update not counted";
  out["gflops"] = seconds > 0.0 ? flop * o.iterations / seconds * 1e-9 : 0.0;
  out["final_loss"] = sr.loss;
  out["final_mse_per_output_unit"] = sr.mse_per_output_unit;
  out["libtorch_available"] = peer_available();
  out["libtorch"] = peer_description();
  if (torch) {
    out["libtorch_threads"] = peer_threads();
    out["libtorch_iterations"] = torch_iterations;
    out["libtorch_extrapolated"] = extrapolated;
    out["libtorch_measured_seconds"] = tr.seconds;
    out["libtorch_cpu_seconds"] = libtorch_cpu_seconds;
    out["libtorch_measured_cpu_seconds"] = tr.cpu_seconds;
    out["libtorch_seconds"] = libtorch_seconds;
    out["libtorch_iterations_per_second"] = tr.seconds > 0.0 ? torch_iterations / tr.seconds : 0.0;
    out["libtorch_gflops"] = libtorch_seconds > 0.0 ? flop * o.iterations / libtorch_seconds * 1e-9 : 0.0;
    out["speedup"] = speedup;
    // the same ratio in process CPU time (both run one thread): steadier on a loaded machine
    out["speedup_cpu_time"] = situated_cpu > 0.0 ? libtorch_cpu_seconds / situated_cpu : 0.0;
    out["libtorch_final_loss"] = tr.loss;
    out["libtorch_final_mse_per_output_unit"] = tr.loss * per_unit;
    // J of both trainings at the same iterations (they drift apart: float rounding differs)
    json curve = json::array();
    const int every = std::max(report_every, (torch_iterations / 10) / report_every * report_every);
    for (std::size_t i = 0; i < tr.history_iteration.size(); ++i) {
      const int it = tr.history_iteration[i];
      if (it % every != 0) continue;
      const std::optional<double> sl = history_loss(sr, it);
      curve.push_back({{"iteration", it}, {"situated", sl ? json(*sl) : json(nullptr)},
                       {"libtorch", tr.history_loss[i]}});
    }
    const std::optional<double> sl = history_loss(sr, torch_iterations);
    curve.push_back({{"iteration", torch_iterations}, {"situated", sl ? json(*sl) : json(nullptr)},
                     {"libtorch", tr.loss}});
    out["loss_history"] = curve;
  } else {
    out["libtorch_seconds"] = nullptr;
    out["speedup"] = nullptr;
  }
  // Gradient agreement at situated's initial weights and c0s (copied into libtorch). Keys:
  // "double" situated loss_and_gradient() vs libtorch float64; "float" situated's float
  // training kernel vs libtorch float32; the others against situated's double gradient.
  // Relative = max abs difference / max abs gradient.
  out["gradient_check"] = at_start.j;
  out["gradient_max_abs_diff"] = at_start.j["gradient_max_abs_diff"];
  out["gradient_max_rel_diff"] = at_start.j["gradient_max_rel_diff"];
  out["gradient_tolerance"] = {{"float", kFloatTolerance}, {"double", kDoubleTolerance}};
  out["gradients_agree"] = at_start.agree;
  // The same at situated's trained weights and c0s. Only the double comparison is judged there
  // (gradients_agree_trained): near a minimum the gradient is small (max |g| ~1e-3), and float
  // rounding of J's residuals is large relative to it (float diffs ~1e-4-1e-3 of max |g|).
  out["gradient_check_trained"] = at_trained.j;
  out["gradients_agree_trained"] = at_trained.agree;
  // The same few descent steps in double in both from the same state, with and without the
  // clipping: how far apart the parameters end, absolute and relative to the largest parameter
  // change. Unclipped they differ by rounding only; clipped also by the 1e-6 that
  // clip_grad_norm_ adds to the norm, and the trajectories diverge from there (which is why the
  // final losses of the two 40,000-iteration trainings differ).
  bool descent_agrees = true;
  if (torch) {
    descent_agrees = descent["unclipped"]["parameter_max_rel_diff_to_max_change"].get<double>() < kDoubleTolerance;
    out["descent_check"] = descent;
    out["descent_agrees"] = descent_agrees;
  }
  out["machine"] = {{"nproc", nproc()},
                    {"online_cpus", sysconf(_SC_NPROCESSORS_ONLN)},
                    {"cpu_model", cpu_model()},
                    {"loadavg_start", load_start},
                    {"loadavg_end", load_end}};
  out["target_seconds"] = kTargetSeconds;
  out["target_speedup"] = kTargetSpeedup;
  out["target_iterations"] = kTargetIterations;
  out["seconds_for_target_iterations"] = seconds_for_target;
  out["meets_targets"] = meets;

  // The table.
  std::ostringstream t;
  t << "situated bench train: " << o.samples << " samples, net " << out["net"].get<std::string>()
    << ", kClosedLoopFreeC0 (" << windows << " windows x " << steps << " steps), "
    << o.iterations << " iterations, one thread\n";
  t << "  " << std::string(28, ' ') << "situated_rnn      "
    << (torch ? peer_description() : peer_available() ? "libtorch (skipped: --no-libtorch)" : "libtorch (unavailable)") << '\n';
  auto row = [&](const std::string& name, const std::string& a, const std::string& b) {
    std::string n = name;
    n.resize(28, ' ');
    std::string as = a;
    if (as.size() < 18) as.resize(18, ' ');
    t << "  " << n << as << b << '\n';
  };
  const std::string na = torch ? "" : "-";
  row("seconds", fmt("%.3f", seconds),
      torch ? fmt("%.2f", libtorch_seconds) + (extrapolated ? " (extrapolated from " + std::to_string(torch_iterations) + " it)" : "") : na);
  row("cpu seconds", fmt("%.3f", situated_cpu), torch ? fmt("%.2f", libtorch_cpu_seconds) : na);
  row("iterations/s", fmt("%.0f", out["iterations_per_second"].get<double>()),
      torch ? fmt("%.0f", out["libtorch_iterations_per_second"].get<double>()) : na);
  row("GFLOP/s (matrix products)", fmt("%.2f", out["gflops"].get<double>()),
      torch ? fmt("%.3f", out["libtorch_gflops"].get<double>()) : na);
  const std::string at_torch_it = extrapolated ? " (after " + std::to_string(torch_iterations) + " it)" : "";
  row("final J", fmt("%.6f", sr.loss), torch ? fmt("%.6f", tr.loss) + at_torch_it : na);
  row("final MSE per output unit", fmt("%.3g", sr.mse_per_output_unit), torch ? fmt("%.3g", tr.loss * per_unit) + at_torch_it : na);
  t << "  flop per iteration " << flop_per_iteration << " (6 T B H (I + O))\n";
  if (torch) {
    t << "  speedup " << fmt("%.1f", speedup) << "x (target " << kTargetSpeedup << "x; in cpu time "
      << fmt("%.1f", out["speedup_cpu_time"].get<double>()) << "x), "
      << fmt("%.3f", seconds_for_target) << " s per " << kTargetIterations << " iterations (target < "
      << kTargetSeconds << " s): " << (meets ? "targets met" : "targets NOT met") << '\n';
  }
  const json& rel = at_start.j["gradient_max_rel_diff"];
  const json& abs = at_start.j["gradient_max_abs_diff"];
  t << "  gradient at the initial weights, max |g| " << fmt("%.3g", at_start.j["gradient_max_abs"].get<double>()) << ":\n";
  for (auto it = rel.begin(); it != rel.end(); ++it) {
    std::string k = it.key();
    k.resize(36, ' ');
    t << "    " << k << " max abs diff " << fmt("%.3g", abs[it.key()].get<double>()) << ", relative "
      << fmt("%.3g", it.value().get<double>()) << '\n';
  }
  t << "  gradients agree (relative < " << kFloatTolerance << " float, < " << kDoubleTolerance
    << " double): " << (at_start.agree ? "yes" : "NO") << '\n';
  if (torch) {
    t << "  at the trained weights, max |g| " << fmt("%.3g", at_trained.j["gradient_max_abs"].get<double>())
      << ": double relative diff " << fmt("%.3g", at_trained.j["gradient_max_rel_diff"].value("double", 0.0))
      << " (" << (at_trained.agree ? "agrees" : "DISAGREES") << "), float "
      << fmt("%.3g", at_trained.j["gradient_max_rel_diff"].value("float", 0.0)) << " (float rounding, not judged)\n";
    for (const char* k : {"clipped", "unclipped"}) {
      const json& d = descent[k];
      t << "  " << d["iterations"].get<int>() << " descent steps in double, " << k << ": J "
        << fmt("%.12g", d["situated_loss"].get<double>()) << " / " << fmt("%.12g", d["libtorch_loss"].get<double>())
        << ", parameters apart by " << fmt("%.3g", d["parameter_max_abs_diff"].get<double>())
        << " (relative to the largest change " << fmt("%.3g", d["parameter_max_rel_diff_to_max_change"].get<double>())
        << ")\n";
    }
    t << "  descent agrees (unclipped, relative < " << kDoubleTolerance << "): " << (descent_agrees ? "yes" : "NO")
      << "; with clipping libtorch adds 1e-6 to the norm, and the trajectories diverge from there\n";
  }
  std::cout << t.str() << std::flush;

  if (!o.json_path.empty()) {
    std::ofstream f(o.json_path);
    if (!f) throw std::runtime_error("cannot write " + o.json_path);
    f << out.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + o.json_path);
    std::cerr << "bench train: wrote " << o.json_path << '\n';
  }
  return at_start.agree && descent_agrees ? 0 : 1;
}

}  // namespace
}  // namespace situated::bench_train

int main(int argc, char** argv) {
  using situated::bench_train::Options;
  Options o;
  CLI::App app{
      "situated_bench_train: situated_rnn's BPTT training (the paper's 10-12-9 net, 193 samples, "
      "15-step closed-loop windows with learned c0s) against the same training in libtorch, one "
      "thread each; also compares their gradients"};
  app.add_option("--json", o.json_path, "Write the results as JSON to this file");
  app.add_option("--iterations", o.iterations, "Gradient steps of the training (default 40000)")
      ->check(CLI::PositiveNumber);
  app.add_option("--torch-iterations", o.torch_iterations,
                 "Steps run in libtorch (default: as many as --iterations); fewer are extrapolated "
                 "linearly to --iterations, and the JSON says so")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--require-libtorch", o.require_libtorch, "Exit with status 3 when built without libtorch");
  app.add_flag("--no-libtorch", o.no_libtorch, "Skip the libtorch peer (situated only)");
  app.add_option("--samples", o.samples, "Samples of the training sequence (default 193)")->check(CLI::Range(2, 1000000));
  app.add_option("--states", o.states, "States of the synthetic environment (default 10)")->check(CLI::PositiveNumber);
  app.add_option("--classes", o.classes, "Distinct emissions among the states (default 5; 0 = one per state)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--env-seed", o.env_seed, "Seed of the environment (default 7)");
  app.add_option("--walk-seed", o.walk_seed, "Seed of the walk (default 11)");
  app.add_option("--seed", o.seed, "Seed of the initial weights (default 1)");
  app.add_option("--hidden", o.hidden, "Hidden units (default: the paper's 12; other sizes run the dynamic-size kernel)")
      ->check(CLI::PositiveNumber);
  app.add_option("--context", o.context, "Context units (default: the paper's 4; other sizes run the dynamic-size kernel)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0
  }
  try {
    return situated::bench_train::run(o);
  } catch (const std::exception& e) {
    std::cerr << "situated_bench_train: " << e.what() << '\n';
    return 1;
  }
}
