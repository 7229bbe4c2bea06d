// The libtorch peer (see torch_peer.hpp), written the way a libtorch user would write the
// paper's training: the weights and the windows' initial contexts are tensors with
// requires_grad, the 10-12-9 net is two torch::nn::functional::linear + torch::sigmoid per step,
// the closed loop is unrolled over the windows' steps with every window one row of the batch,
// J of eq. (3) is a masked sum of squares, and each iteration is zero_grad, forward, backward,
// clip_grad_norm_, SGD step. Nothing here is tuned for speed beyond what that code does.
//
// The only translation unit that includes torch headers (its own library target, without the
// project's warning flags).
#include "torch_peer.hpp"

#include <torch/torch.h>
#include <torch/version.h>

#include <chrono>
#include <cstdint>
#include <ctime>
#include <stdexcept>

namespace situated::bench_train {

namespace {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A copy of a row-major double array as a tensor of the given shape and dtype.
torch::Tensor tensor_of(const std::vector<double>& v, std::vector<int64_t> shape, torch::Dtype dtype) {
  int64_t n = 1;
  for (int64_t s : shape) n *= s;
  if (static_cast<int64_t>(v.size()) != n) throw std::invalid_argument("torch peer: array of the wrong size");
  return torch::from_blob(const_cast<double*>(v.data()), shape, torch::kFloat64).to(dtype).clone();
}

// The net's parameters as leaf tensors with requires_grad.
struct Net {
  torch::Tensor w1;  // H x (P+1+C)
  torch::Tensor b1;  // H
  torch::Tensor w2;  // (P+C) x H
  torch::Tensor b2;  // P+C
  torch::Tensor c0;  // B x C: one initial context per window
  std::vector<torch::Tensor> parameters() const { return {w1, b1, w2, b2, c0}; }
};

// The fixed data of the windows, batched: row b is window b.
struct Batch {
  torch::Tensor p0;      // B x P: actual p at the first sample
  torch::Tensor x;       // T x B x 1: motor commands
  torch::Tensor target;  // T x B x P: p_{t+1}
  torch::Tensor mask;    // T x B x 1: 1 for the window's predictions
};

Net make_net(const PeerProblem& pr, torch::Dtype dtype) {
  const int64_t h = pr.hidden, nin = pr.p + 1 + pr.c, nout = pr.p + pr.c;
  if (static_cast<int64_t>(pr.theta.size()) != h * (nin + 1) + nout * (h + 1))
    throw std::invalid_argument("torch peer: theta of the wrong size");
  // situated_rnn's theta is column-major: vec(W1) is W1^T row-major.
  const double* t = pr.theta.data();
  auto block = [&](int64_t rows, int64_t cols) {
    torch::Tensor m = torch::from_blob(const_cast<double*>(t), {cols, rows}, torch::kFloat64).t();
    t += rows * cols;
    return m;
  };
  Net net;
  net.w1 = block(h, nin).to(dtype).contiguous().clone().requires_grad_(true);
  net.b1 = block(h, 1).reshape({h}).to(dtype).clone().requires_grad_(true);
  net.w2 = block(nout, h).to(dtype).contiguous().clone().requires_grad_(true);
  net.b2 = block(nout, 1).reshape({nout}).to(dtype).clone().requires_grad_(true);
  // c0 is C x B column-major = B x C row-major
  net.c0 = tensor_of(pr.c0, {pr.windows, pr.c}, dtype).requires_grad_(true);
  return net;
}

Batch make_batch(const PeerProblem& pr, torch::Dtype dtype) {
  Batch b;
  b.p0 = tensor_of(pr.p0, {pr.windows, pr.p}, dtype);
  b.x = tensor_of(pr.x, {pr.steps, pr.windows, 1}, dtype);
  b.target = tensor_of(pr.target, {pr.steps, pr.windows, pr.p}, dtype);
  b.mask = tensor_of(pr.mask, {pr.steps, pr.windows, 1}, dtype);
  return b;
}

// J of eq. (3) over every window, closed loop (kClosedLoopFreeC0): step 0 takes the actual p_0
// and the window's c0, every later step the previous prediction and context.
torch::Tensor loss_j(const Net& net, const Batch& data, int64_t p_units) {
  torch::Tensor p = data.p0;
  torch::Tensor c = net.c0;
  std::vector<torch::Tensor> predictions;
  const int64_t steps = data.x.size(0);
  predictions.reserve(static_cast<std::size_t>(steps));
  for (int64_t t = 0; t < steps; ++t) {
    const torch::Tensor input = torch::cat({p, data.x[t], c}, 1);  // [p_n; x_n; c_n]
    const torch::Tensor hidden = torch::sigmoid(torch::nn::functional::linear(input, net.w1, net.b1));
    const torch::Tensor out = torch::sigmoid(torch::nn::functional::linear(hidden, net.w2, net.b2));
    p = out.slice(1, 0, p_units);  // p-hat_{n+1}, fed back
    c = out.slice(1, p_units);     // c_{n+1}
    predictions.push_back(p);
  }
  const torch::Tensor err = (torch::stack(predictions) - data.target) * data.mask;
  return 0.5 * err.pow(2).sum();
}

// [vec(w1); b1; vec(w2); b2; vec(c0^T)] as doubles: situated_rnn's layout of [theta; c0]
// (column-major vec: W^T row-major; c0 B x C row-major = C x B column-major).
std::vector<double> situated_layout(const torch::Tensor& w1, const torch::Tensor& b1, const torch::Tensor& w2,
                                    const torch::Tensor& b2, const torch::Tensor& c0) {
  std::vector<double> v;
  for (const torch::Tensor& t : {w1.t(), b1, w2.t(), b2, c0}) {
    const torch::Tensor d = t.detach().to(torch::kFloat64).contiguous();
    const double* p = d.data_ptr<double>();
    v.insert(v.end(), p, p + d.numel());
  }
  return v;
}

}  // namespace

bool peer_available() { return true; }

std::string peer_description() { return std::string("libtorch ") + TORCH_VERSION; }

void peer_single_thread() {
  at::set_num_threads(1);
  try {
    at::set_num_interop_threads(1);
  } catch (const std::exception&) {
    // already set (it can be set once per process); the intra-op count is what matters here
  }
}

int peer_threads() { return at::get_num_threads(); }

PeerGradient peer_gradient(const PeerProblem& problem, bool double_precision) {
  const torch::Dtype dtype = double_precision ? torch::kFloat64 : torch::kFloat32;
  const Net net = make_net(problem, dtype);
  const Batch data = make_batch(problem, dtype);
  const torch::Tensor j = loss_j(net, data, problem.p);
  j.backward();
  return PeerGradient{j.item<double>(), situated_layout(net.w1.grad(), net.b1.grad(), net.w2.grad(),
                                                         net.b2.grad(), net.c0.grad())};
}

PeerTraining peer_train(const PeerProblem& problem, int iterations, int report_every,
                        bool double_precision) {
  const torch::Dtype dtype = double_precision ? torch::kFloat64 : torch::kFloat32;
  const Net net = make_net(problem, dtype);
  const Batch data = make_batch(problem, dtype);
  const std::vector<torch::Tensor> params = net.parameters();
  torch::optim::SGD optimizer(params, torch::optim::SGDOptions(problem.learning_rate).momentum(problem.momentum));
  PeerTraining out;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  for (int it = 0; it < iterations; ++it) {
    optimizer.zero_grad();
    const torch::Tensor j = loss_j(net, data, problem.p);
    if (report_every > 0 && it % report_every == 0) {
      out.history_iteration.push_back(it);
      out.history_loss.push_back(j.item<double>());
    }
    j.backward();
    if (problem.clip_norm > 0.0) torch::nn::utils::clip_grad_norm_(params, problem.clip_norm);
    optimizer.step();
  }
  out.cpu_seconds = process_cpu_seconds() - cpu0;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.iterations = iterations;
  {
    torch::NoGradGuard no_grad;
    out.loss = loss_j(net, data, problem.p).item<double>();
  }
  out.final_parameters = situated_layout(net.w1, net.b1, net.w2, net.b2, net.c0);
  return out;
}

}  // namespace situated::bench_train
