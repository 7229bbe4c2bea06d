#include "situated/rnn/train.hpp"

#include "situated/rnn/detail/bptt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace situated::rnn {

namespace {

// The random contexts of kWarmupClosedLoop come from their own stream, so that changing the
// number of weights does not change them.
constexpr std::uint64_t kContextStream = 0x632BE59BD9B4E019ull;

bool free_c0(TrainMode mode) { return mode != TrainMode::kWarmupClosedLoop; }

// Steps of a window that take the actual p as input.
int actual_inputs(const TrainConfig& config, int length) {
  switch (config.mode) {
    case TrainMode::kClosedLoopFreeC0:
      return 1;
    case TrainMode::kWarmupClosedLoop:
      return std::min(config.warmup, length - 1);
    case TrainMode::kTeacherForced:
      return length - 1;
  }
  return 1;
}

std::vector<detail::WindowPlan> make_plan(const std::vector<Window>& windows,
                                          const TrainConfig& config) {
  std::vector<detail::WindowPlan> plan;
  plan.reserve(windows.size());
  for (const Window& w : windows) {
    const int length = static_cast<int>(w.length);
    plan.push_back(detail::WindowPlan{w.start, length, actual_inputs(config, length)});
  }
  return plan;
}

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

template <typename S, int P, int C, int H>
TrainResult train_impl(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                       const ProgressFn& progress) {
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const Sizes& sizes = start.model.sizes();
  const std::vector<Window> windows = make_windows(data.size(), config);
  detail::Bptt<S, P, C, H> kernel(sizes, data, make_plan(windows, config));
  const Eigen::Index n_theta = kernel.param_count();
  const Eigen::Index nb = kernel.windows();
  const bool learn_c0 = free_c0(config.mode);

  // z = [theta; vec(c0)]
  Vec z(n_theta + Eigen::Index{sizes.c} * nb);
  z.head(n_theta) = start.model.params().cast<S>();
  if (learn_c0 && start.c0.size() > 0) {
    if (start.c0.rows() != sizes.c || start.c0.cols() != nb)
      throw std::invalid_argument("rnn::train: start.c0 must be C x windows");
    z.tail(z.size() - n_theta) = start.c0.reshaped().cast<S>();
  } else {
    z.tail(z.size() - n_theta).setConstant(static_cast<S>(config.c0_init));
  }

  std::vector<TrainRecord> history;
  const int report_every = std::max(config.report_every, 1);
  history.reserve(static_cast<std::size_t>(config.iterations / report_every + 2));
  const double per_unit = 2.0 / (static_cast<double>(kernel.predictions()) * sizes.p);
  detail::DescentSettings settings;
  settings.iterations = config.iterations;
  settings.learning_rate = config.learning_rate;
  settings.momentum = config.momentum;
  settings.clip_norm = config.clip_norm;
  settings.report_every = report_every;
  settings.random_c0 = !learn_c0;
  settings.adam = config.adam;
  settings.beta1 = config.adam_beta1;
  settings.beta2 = config.adam_beta2;
  settings.weight_decay = config.weight_decay;
  settings.input_noise = config.input_noise;
  Rng context_rng(config.seed ^ kContextStream);

  const std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  const int steps = detail::descend<S>(kernel, z, settings, context_rng, [&](int it, double loss) {
    history.push_back(TrainRecord{it, loss, loss * per_unit});
    if (progress) progress(it, loss);
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  kernel.perturb_inputs(0.0, context_rng);  // the final J on the clean inputs
  // J of the final state (kWarmupClosedLoop: under one more draw of random contexts)
  Eigen::Map<const Vec> theta(z.data(), n_theta);
  Eigen::Map<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> c0(z.data() + n_theta, sizes.c, nb);
  if (!learn_c0) {
    for (Eigen::Index i = 0; i < c0.size(); ++i) c0.data()[i] = static_cast<S>(context_rng.uniform());
  }
  const double loss = static_cast<double>(kernel.loss(theta, c0));
  if (history.empty() || history.back().iteration != steps)
    history.push_back(TrainRecord{steps, loss, loss * per_unit});

  TrainedModel trained{ForwardModel(sizes, theta.template cast<double>()),
                       learn_c0 ? Eigen::MatrixXd(c0.template cast<double>())
                                : Eigen::MatrixXd(sizes.c, 0),
                       windows};
  return TrainResult{std::move(trained), std::move(history), loss, loss * per_unit, steps,
                     steps < config.iterations, seconds};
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
    return paper ? train_impl<float, 5, 4, 12>(start, data, config, progress)
                 : train_impl<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(
                       start, data, config, progress);
  }
  return paper ? train_impl<double, 5, 4, 12>(start, data, config, progress)
               : train_impl<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>(
                     start, data, config, progress);
}

}  // namespace situated::rnn
