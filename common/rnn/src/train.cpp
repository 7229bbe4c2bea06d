#include "situated/rnn/train.hpp"

#include "train_impl.hpp"

#include "situated/rnn/detail/bptt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace situated::rnn {

namespace {

using detail::free_c0;
using detail::make_plan;
using detail::train_impl;

void check_config(const TrainConfig& config) {
  if (config.iterations < 0) throw std::invalid_argument("rnn::TrainConfig: iterations < 0");
  if (!(config.learning_rate >= 0.0) || !std::isfinite(config.learning_rate))
    throw std::invalid_argument("rnn::TrainConfig: learning_rate must be finite and >= 0");
  if (!(config.momentum >= 0.0 && config.momentum < 1.0))
    throw std::invalid_argument("rnn::TrainConfig: momentum must be in [0, 1)");
  if (!(config.clip_norm >= 0.0)) throw std::invalid_argument("rnn::TrainConfig: clip_norm < 0");
  if (!(config.weight_decay >= 0.0) || !std::isfinite(config.weight_decay))
    throw std::invalid_argument("rnn::TrainConfig: weight_decay must be finite and >= 0");
  if (!(config.input_noise >= 0.0) || !std::isfinite(config.input_noise))
    throw std::invalid_argument("rnn::TrainConfig: input_noise must be finite and >= 0");
}

bool is_paper_size(const Sizes& s) { return s == sizes_defaults(); }

// The float descent compiled for AVX2 and FMA is used where the CPU has both, unless the
// environment sets SITUATED_RNN_ISA=generic (for comparisons on one machine).
bool avx2_fma_usable() {
#if SITUATED_RNN_AVX2_FMA
  static const bool usable = [] {
    const char* isa = std::getenv("SITUATED_RNN_ISA");
    if (isa != nullptr && std::string(isa) == "generic") return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return usable;
#else
  return false;
#endif
}

}  // namespace

TrainConfig train_config_defaults() {
  TrainConfig c;
  c.mode = TrainMode::kClosedLoopFreeC0;
  c.window = 15;
  c.warmup = 10;
  c.lookahead = 7;
  c.min_window = 5;
  c.iterations = 20000;
  c.learning_rate = 0.1;
  c.momentum = 0.9;
  c.clip_norm = 1.0;
  c.init_scale = 0.1;
  c.c0_init = 0.5;
  c.seed = 1;
  c.report_every = 100;
  c.precision = Precision::kFloat;
  return c;
}

int window_length(const TrainConfig& config) {
  return config.mode == TrainMode::kWarmupClosedLoop ? config.warmup + config.lookahead
                                                     : config.window;
}

std::vector<Window> make_windows(Eigen::Index samples, const TrainConfig& config) {
  if (config.mode == TrainMode::kWarmupClosedLoop && (config.warmup < 1 || config.lookahead < 1))
    throw std::invalid_argument("rnn::make_windows: warmup and lookahead must be >= 1");
  const Eigen::Index length = window_length(config);
  if (length < 2) throw std::invalid_argument("rnn::make_windows: a window needs >= 2 samples");
  if (config.stride < 0) throw std::invalid_argument("rnn::make_windows: stride must be >= 0");
  std::vector<Window> windows;
  if (config.stride > 0 && config.stride < length) {
    Eigen::Index s = 0;
    for (; s + length <= samples; s += config.stride) windows.push_back(Window{s, length});
    if (!windows.empty() && windows.back().start + length < samples) windows.push_back(Window{samples - length, length});
    return windows;
  }
  Eigen::Index start = 0;
  for (; start + length <= samples; start += length) windows.push_back(Window{start, length});
  const Eigen::Index rest = samples - start;
  if (rest >= std::max<Eigen::Index>(config.min_window, 2)) windows.push_back(Window{start, rest});
  return windows;
}

TrainedModel initial_model(const Sizes& sizes, const Dataset& data, const TrainConfig& config) {
  validate(data, sizes);
  std::vector<Window> windows = make_windows(data.size(), config);
  const Eigen::Index nc = free_c0(config.mode) ? static_cast<Eigen::Index>(windows.size()) : 0;
  return TrainedModel{ForwardModel::random(sizes, config.init_scale, config.seed),
                      Eigen::MatrixXd::Constant(sizes.c, nc, config.c0_init), std::move(windows)};
}

LossGradient loss_and_gradient(const TrainedModel& model, const Dataset& data,
                               const TrainConfig& config, Rng& rng) {
  const Sizes& sizes = model.model.sizes();
  validate(data, sizes);
  const std::vector<Window> windows = make_windows(data.size(), config);
  if (windows.empty()) throw std::invalid_argument("rnn::loss_and_gradient: no window fits the data");
  const Eigen::Index nb = static_cast<Eigen::Index>(windows.size());
  const bool learn_c0 = free_c0(config.mode);
  Eigen::MatrixXd c0(sizes.c, nb);
  if (learn_c0) {
    if (model.c0.rows() != sizes.c || model.c0.cols() != nb)
      throw std::invalid_argument("rnn::loss_and_gradient: c0 must be C x " + std::to_string(nb));
    c0 = model.c0;
  } else {
    for (Eigen::Index i = 0; i < c0.size(); ++i) c0.data()[i] = rng.uniform();
  }
  const std::vector<detail::WindowPlan> plan = make_plan(windows, config);
  Eigen::VectorXd g_theta(param_layout(sizes).size);
  Eigen::MatrixXd g_c0(sizes.c, nb);
  double loss = 0.0;
  Eigen::Index predictions = 0;
  if (is_paper_size(sizes)) {
    detail::Bptt<double, 5, 4, 12> kernel(sizes, data, plan);
    loss = kernel.loss_and_gradient(model.model.params(), c0, g_theta, g_c0);
    predictions = kernel.predictions();
  } else {
    detail::Bptt<double> kernel(sizes, data, plan);
    loss = kernel.loss_and_gradient(model.model.params(), c0, g_theta, g_c0);
    predictions = kernel.predictions();
  }
  LossGradient out;
  out.loss = loss;
  out.predictions = predictions;
  out.gradient.resize(g_theta.size() + (learn_c0 ? g_c0.size() : 0));
  out.gradient.head(g_theta.size()) = g_theta;
  if (learn_c0) out.gradient.tail(g_c0.size()) = g_c0.reshaped();
  return out;
}

TrainResult train(const Dataset& data, const Sizes& sizes, const TrainConfig& config,
                  const ProgressFn& progress) {
  return train(initial_model(sizes, data, config), data, config, progress);
}

TrainResult train(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                  const ProgressFn& progress) {
  check_config(config);
  const Sizes& sizes = start.model.sizes();
  validate(data, sizes);
  if (make_windows(data.size(), config).empty())
    throw std::invalid_argument("rnn::train: no window fits the data");
  const bool paper = is_paper_size(sizes);
  if (config.precision == Precision::kFloat) {
    if (avx2_fma_usable()) return detail::train_float_avx2_fma(start, data, config, progress, paper);
    return paper ? train_impl<float, 5, 4, 12>(start, data, config, progress)
                 : train_impl<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(
                       start, data, config, progress);
  }
  return paper ? train_impl<double, 5, 4, 12>(start, data, config, progress)
               : train_impl<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(
                     start, data, config, progress);
}

}  // namespace situated::rnn
