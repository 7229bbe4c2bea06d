// Learning the forward model (section 4.1, eq. 3): J = 1/2 sum_n |p_n - p-hat_n|^2 minimised by
// back-propagation through time over the unrolled cascade, all windows of the sequence trained
// together (one gradient step per iteration on the summed J), by gradient descent with momentum
// and a clipped gradient.
#pragma once

#include "situated/core/random.hpp"
#include "situated/rnn/dataset.hpp"
#include "situated/rnn/model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace situated::rnn {

enum class TrainMode {
  // The paper: each window w has its own initial context c0_w, learned with the weights; step 0
  // takes the actual p at the window start, every later step takes the previous prediction
  // (closed loop, the gradient flows through it); J over every prediction.
  kClosedLoopFreeC0,
  // Each window starts from a random context (uniform in [0, 1), fresh every iteration), takes
  // the actual p for its first `warmup` steps (open loop: entrainment, situating) and then runs
  // closed loop for `lookahead` predictions; J over every prediction of both parts. Window
  // length warmup + lookahead. Trains situating as well as lookahead; no c0 is learned.
  kWarmupClosedLoop,
  // Open loop throughout (the actual p is always the input, the context carried over); c0 free
  // per window as in kClosedLoopFreeC0. For comparison.
  kTeacherForced,
};

// Arithmetic of the BPTT kernel inside train(). loss_and_gradient() is always double.
enum class Precision { kFloat, kDouble };

struct TrainConfig {
  TrainMode mode = TrainMode::kClosedLoopFreeC0;
  int window = 0;          // samples per window (kClosedLoopFreeC0, kTeacherForced)
  int warmup = 0;          // kWarmupClosedLoop: samples fed in as actual p before the closed loop
  int lookahead = 0;       // kWarmupClosedLoop: closed-loop predictions after the warmup
  int min_window = 0;      // samples: the last, shorter window is kept when at least this long
  int stride = 0;          // samples between window starts; 0 = the window length (consecutive,
                           // non-overlapping: the paper). Shorter: overlapping windows, every
                           // one full length, the last ending at the last sample
  int iterations = 0;      // gradient steps
  double learning_rate = 0.0;  // step per unit of dJ/dtheta (J summed over all windows)
  double momentum = 0.0;       // 0..1: fraction of the previous step kept
  double clip_norm = 0.0;      // the gradient (weights and c0s) is scaled down to this global L2
                               // norm when longer; 0 = no clipping
  double init_scale = 0.0;     // initial weights and biases uniform in [-init_scale, init_scale]
  double c0_init = 0.0;        // initial value of every unit of every free c0 (sigmoid range)
  std::uint64_t seed = 0;      // initial weights and kWarmupClosedLoop's random contexts
  int report_every = 0;        // iterations between history records and progress calls
  Precision precision = Precision::kFloat;
  bool adam = false;           // Adam instead of momentum (learning_rate is then Adam's step, ~0.01)
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  // Beyond the paper, both off at 0 (regularisers for a model trained on few samples):
  double weight_decay = 0.0;   // per iteration, weight_decay * theta is added to dJ/dtheta (an
                               // L2 penalty weight_decay / 2 |theta|^2 on weights and biases; not
                               // part of the J that is reported)
  double input_noise = 0.0;    // sensory units: every iteration the actual p fed in at the
                               // open-loop steps gets fresh Gaussian noise of this standard
                               // deviation (the targets stay clean): robust to input jitter
};

// Chosen by measurement on 193 samples of synthetic finite-state environments with the 10-12-9
// net, 6 seeds each (common/rnn/README.md has the runs):
//  * mode kClosedLoopFreeC0 (the paper); window 15 (the paper); warmup 10 + lookahead 7 (the
//    situating test of section 5.1: situate, then 7 branching steps); min_window 5 (a shorter
//    tail is mostly fitted by its own free c0);
//  * iterations 20000 (the paper's first training round);
//  * learning_rate 0.1, momentum 0.9, clip_norm 1: every run reached the 0.01 criterion within
//    1,800 iterations; without clipping the same rate saturates the net (median final MSE
//    0.09-0.2, 17 of 18 runs never at 0.01), lr 0.02 needs up to 15,000 iterations, lr 0.3 ends above 0.01 in half the runs
//    of a hidden-state environment;
//  * init_scale 0.1 (0.1-0.5 are alike), c0_init 0.5 (the middle of the context units' range);
//  * seed 1, report_every 100;
//  * precision float: ~55,000 iterations/s against ~19,000 in double (the double logistic is
//    slow), same learning curves.
TrainConfig train_config_defaults();

// Samples per window for the config's mode: window, or warmup + lookahead.
int window_length(const TrainConfig& config);

// Consecutive non-overlapping windows of window_length(config) samples from sample 0; the last,
// shorter one kept when it has at least max(min_window, 2) samples. With 0 < stride < length:
// windows starting every stride samples, all full length, plus one ending at the last sample. Throws
// std::invalid_argument for a window shorter than 2 samples or a bad warmup / lookahead.
std::vector<Window> make_windows(Eigen::Index samples, const TrainConfig& config);

// What training produces: the weights, and the learned initial context of each window.
struct TrainedModel {
  ForwardModel model;
  Eigen::MatrixXd c0;           // C x windows: c0 of each window (empty in kWarmupClosedLoop)
  std::vector<Window> windows;  // the windows c0 belongs to
};

// The state train() starts from: random weights from config.seed and config.init_scale, every
// free c0 at config.c0_init (none for kWarmupClosedLoop).
TrainedModel initial_model(const Sizes& sizes, const Dataset& data, const TrainConfig& config);

// J and its gradient.
struct LossGradient {
  double loss = 0.0;            // J of eq. (3), summed over every window
  Eigen::VectorXd gradient;     // [dJ/dtheta; vec(dJ/dc0)] (theta as in ParamLayout; c0 C x
                                // windows column-major; no c0 part in kWarmupClosedLoop)
  Eigen::Index predictions = 0; // predicted p vectors that entered J
};

// One evaluation of J and its gradient by BPTT in double, windows from make_windows(). For
// kWarmupClosedLoop the random contexts are drawn from rng (C x windows uniforms in [0, 1),
// column by column); the other modes use model.c0 (C x windows) and leave rng alone. Throws
// std::invalid_argument on inconsistent sizes.
LossGradient loss_and_gradient(const TrainedModel& model, const Dataset& data,
                               const TrainConfig& config, Rng& rng);

struct TrainRecord {
  int iteration = 0;               // gradient steps taken before this evaluation
  double loss = 0.0;               // J
  double mse_per_output_unit = 0.0;  // 2 J / (predictions * P)
};

struct TrainResult {
  TrainedModel trained;
  std::vector<TrainRecord> history;  // every report_every iterations, and after the last step
  double loss = 0.0;                 // J after the last step
  // The paper's stopping criterion (section 5.1): the mean square learning error per output
  // unit, 2 J / (predictions * P), over the predicted sensory units. The caller trains again
  // from fresh random weights (another seed) while it stays above 0.01.
  double mse_per_output_unit = 0.0;
  int iterations = 0;       // gradient steps taken (fewer than asked only when J became non-finite)
  bool diverged = false;    // J became non-finite (only possible without clipping)
  double seconds = 0.0;     // wall time of the descent
};

// Called every report_every iterations with the iteration and J before its step.
using ProgressFn = std::function<void(int iteration, double loss)>;

// config.iterations steps from initial_model(sizes, data, config).
TrainResult train(const Dataset& data, const Sizes& sizes, const TrainConfig& config,
                  const ProgressFn& progress = {});
// config.iterations more steps from a given state (momentum starts from zero; for
// kWarmupClosedLoop use another seed to draw new random contexts). An empty start.c0 starts
// every free c0 at config.c0_init.
TrainResult train(const TrainedModel& start, const Dataset& data, const TrainConfig& config,
                  const ProgressFn& progress = {});

}  // namespace situated::rnn
