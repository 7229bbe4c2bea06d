// The libtorch peer of the training benchmark: the same network, data, windows and descent as
// situated_rnn's train() in kClosedLoopFreeC0 mode, written with libtorch the natural way
// (tensor parameters with requires_grad, an unrolled closed-loop forward batched over the
// windows, loss.backward(), torch::nn::utils::clip_grad_norm_, torch::optim::SGD, one thread).
//
// This header includes no torch header: torch_peer.cpp implements it with libtorch,
// torch_peer_none.cpp (built when libtorch is not found) reports it unavailable.
#pragma once

#include <string>
#include <vector>

namespace situated::bench_train {

// Everything the peer needs, as plain arrays (row-major, torch's natural layout).
struct PeerProblem {
  int p = 0;        // sensory units P
  int c = 0;        // context units C
  int hidden = 0;   // hidden units H
  int windows = 0;  // B: windows, one batch row each
  int steps = 0;    // T: steps of the longest window (length - 1)
  std::vector<double> p0;      // B x P: the actual p at each window's first sample
  std::vector<double> x;       // T x B: motor command of step t of window b (0 past its end)
  std::vector<double> target;  // T x B x P: p_{t+1} of window b (0 past its end)
  std::vector<double> mask;    // T x B: 1 where step t is a prediction of window b, else 0
  // The parameters in situated_rnn's layout: theta = [vec(W1); b1; vec(W2); b2] (column-major
  // vec, W1 H x (P+1+C), W2 (P+C) x H), and c0 C x B column-major (= B x C row-major).
  std::vector<double> theta;
  std::vector<double> c0;
  double learning_rate = 0.0;
  double momentum = 0.0;
  double clip_norm = 0.0;  // 0 = no clipping
};

struct PeerGradient {
  double loss = 0.0;              // J of eq. (3)
  std::vector<double> gradient;   // [dJ/dtheta; dJ/dc0] in situated_rnn's layout
};

struct PeerTraining {
  int iterations = 0;
  double seconds = 0.0;       // wall time of the iteration loop
  double cpu_seconds = 0.0;   // process CPU time of the loop (all threads)
  double loss = 0.0;          // J after the last step
  std::vector<int> history_iteration;  // J before step i, every report_every iterations
  std::vector<double> history_loss;
  std::vector<double> final_parameters;  // [theta; c0] after the last step, situated's layout
};

// False when the benchmark was built without libtorch.
bool peer_available();
// "libtorch 1.13.1" or why it is unavailable.
std::string peer_description();
// Makes libtorch use one thread (intra- and inter-op).
void peer_single_thread();
// Threads libtorch will use for intra-op parallelism (after peer_single_thread(): 1).
int peer_threads();
// J and its gradient at the problem's theta and c0, in double or float (float32) tensors.
PeerGradient peer_gradient(const PeerProblem& problem, bool double_precision);
// `iterations` steps of SGD with momentum and clipping from the problem's theta and c0, in
// float32 (libtorch's default, and situated_rnn's default precision) or in double.
PeerTraining peer_train(const PeerProblem& problem, int iterations, int report_every,
                        bool double_precision = false);

}  // namespace situated::bench_train
