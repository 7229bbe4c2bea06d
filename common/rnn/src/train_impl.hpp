// train()'s descent for one scalar type and one kernel shape (train.cpp, and train_avx2.cpp
// for the instruction sets it is compiled for). Private to situated_rnn.
#pragma once

#include "situated/rnn/detail/bptt.hpp"
#include "situated/rnn/train.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace situated::rnn::detail {
inline namespace SITUATED_RNN_ISA {


// The random contexts of kWarmupClosedLoop come from their own stream, so that changing the
// number of weights does not change them.
inline constexpr std::uint64_t kContextStream = 0x632BE59BD9B4E019ull;

inline bool free_c0(TrainMode mode) { return mode != TrainMode::kWarmupClosedLoop; }

// Steps of a window that take the actual p as input.
inline int actual_inputs(const TrainConfig& config, int length) {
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

inline std::vector<WindowPlan> make_plan(const std::vector<Window>& windows,
                                          const TrainConfig& config) {
  std::vector<WindowPlan> plan;
  plan.reserve(windows.size());
  for (const Window& w : windows) {
    const int length = static_cast<int>(w.length);
    plan.push_back(WindowPlan{w.start, length, actual_inputs(config, length)});
  }
  return plan;
}

template <typename S, int P, int C, int H>
TrainResult train_impl(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                       const ProgressFn& progress) {
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const Sizes& sizes = start.model.sizes();
  const std::vector<Window> windows = make_windows(data.size(), config);
  Bptt<S, P, C, H> kernel(sizes, data, make_plan(windows, config));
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
  DescentSettings settings;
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
  const int steps = descend<S>(kernel, z, settings, context_rng, [&](int it, double loss) {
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

}  // namespace SITUATED_RNN_ISA
}  // namespace situated::rnn::detail

namespace situated::rnn::detail {

// train_impl<float, ...> (paper_size: the 5-4-12 kernel, else the dynamic one) compiled for AVX2
// and FMA in train_avx2.cpp. Call it only where avx2_fma_usable() is true.
TrainResult train_float_avx2_fma(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                                 const ProgressFn& progress, bool paper_size);

}  // namespace situated::rnn::detail
