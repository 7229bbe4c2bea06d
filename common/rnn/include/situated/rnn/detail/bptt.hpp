// The BPTT kernel behind train() and loss_and_gradient(): every window of the sequence is one
// column of each per-step matrix, so a time step of the whole batch is two small matrix
// products forward and two backward; the weight gradients are two larger products over all
// stored steps at the end. All buffers are allocated in the constructor; loss() and
// loss_and_gradient() allocate nothing. Biases are added column by column together with the
// sigmoid (one pass), so that every stored activation matrix has exactly its layer's rows.
//
// Header-only (templates): instantiated by train.cpp for float and double, for the paper's net
// with compile-time sizes (P = 5, C = 4, H = 12: fixed-size products, about twice as fast) and
// for any size (Eigen::Dynamic). Uses only the inline parts of the public headers.
#pragma once

#include "situated/core/random.hpp"
#include "situated/rnn/dataset.hpp"
#include "situated/rnn/model.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace situated::rnn::detail {

// One window as the kernel sees it.
struct WindowPlan {
  Eigen::Index start = 0;  // first sample
  int length = 0;          // samples (>= 2)
  int actual_inputs = 0;   // steps t = 0..actual_inputs-1 take the actual p_t as input, later
                           // steps the prediction p-hat_t (1..length-1)
};

// Compile-time row counts: fixed when P, C and H are, else Eigen::Dynamic.
template <int P, int C, int H>
struct Shape {
  static constexpr bool kFixed = P != Eigen::Dynamic;
  static_assert((P == Eigen::Dynamic) == (C == Eigen::Dynamic) &&
                    (P == Eigen::Dynamic) == (H == Eigen::Dynamic),
                "P, C and H are all fixed or all Dynamic");
  static constexpr int kIn = kFixed ? P + 1 + C : Eigen::Dynamic;  // [p; x; c]
  static constexpr int kOut = kFixed ? P + C : Eigen::Dynamic;     // [p; c]
  // Rows of W1^T and of the input gradient, padded to whole SIMD packets (zero rows): a 12-row
  // product is faster than a 10-row one.
  static constexpr int kInPad = kFixed ? (kIn + 3) / 4 * 4 : Eigen::Dynamic;
};

template <typename S, int P = Eigen::Dynamic, int C = Eigen::Dynamic, int H = Eigen::Dynamic>
class Bptt {
 public:
  using Sh = Shape<P, C, H>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

  // Throws std::invalid_argument on sizes that do not match the compile-time ones, or windows
  // outside the data.
  Bptt(const Sizes& sizes, const Dataset& data, const std::vector<WindowPlan>& plan)
      : p_(sizes.p), c_(sizes.c), h_(sizes.hidden), nb_(static_cast<Eigen::Index>(plan.size())) {
    if (p_ <= 0 || c_ <= 0 || h_ <= 0) throw std::invalid_argument("Bptt: sizes must be positive");
    if constexpr (Sh::kFixed) {
      if (p_ != P || c_ != C || h_ != H) throw std::invalid_argument("Bptt: sizes differ from the kernel's");
    }
    if (nb_ == 0) throw std::invalid_argument("Bptt: no windows");
    if (data.p.rows() != p_ || data.x.size() != data.p.cols())
      throw std::invalid_argument("Bptt: data does not match the sizes");
    nin_ = p_ + 1 + c_;
    nout_ = p_ + c_;
    n1_ = h_ * (nin_ + 1);
    n2_ = nout_ * (h_ + 1);
    int max_len = 0;
    for (const WindowPlan& w : plan) {
      if (w.length < 2 || w.start < 0 || w.start + w.length > data.size() || w.actual_inputs < 1 ||
          w.actual_inputs > w.length - 1)
        throw std::invalid_argument("Bptt: bad window");
      max_len = std::max(max_len, w.length);
      predictions_ += w.length - 1;
      closed_from_.push_back(w.actual_inputs);
      steps_of_.push_back(w.length - 1);
    }
    steps_ = max_len - 1;
    const Eigen::Index cols = steps_ * nb_;

    w1_.resize(h_, nin_);
    b1_.resize(h_);
    w2_.resize(nout_, h_);
    b2_.resize(nout_);
    w2t_.resize(h_, nout_);
    nin_pad_ = Sh::kFixed ? Sh::kInPad : nin_;
    w1t_.setZero(nin_pad_, h_);
    ones_.setOnes(cols);
    in_.setZero(nin_, cols);
    hid_.setZero(h_, cols);
    out_.setZero(nout_, cols);
    target_.setZero(p_, cols);
    err_.setZero(p_, cols);
    d2_.setZero(nout_, cols);
    d1_.setZero(h_, cols);
    dout_.setZero(nout_, nb_);
    dh_.setZero(h_, nb_);
    din_.setZero(nin_pad_, nb_);

    // The constant part of every step's input: x_n and the actual p_n of the open-loop steps;
    // and the targets p_{n+1}. Steps past a short window's end stay zero.
    for (Eigen::Index b = 0; b < nb_; ++b) {
      const WindowPlan& w = plan[static_cast<std::size_t>(b)];
      for (Eigen::Index t = 0; t < steps_; ++t) {
        const Eigen::Index j = t * nb_ + b;
        if (t >= w.length - 1) continue;
        in_(p_, j) = static_cast<S>(data.x(w.start + t));
        if (t < w.actual_inputs) in_.col(j).head(p_) = data.p.col(w.start + t).cast<S>();
        target_.col(j) = data.p.col(w.start + t + 1).cast<S>();
      }
    }
    clean_p_ = in_.template topRows<P>(p_);
  }

  // The actual p fed in at the open-loop steps, each unit plus fresh Gaussian noise of standard
  // deviation sigma (0: the clean inputs again). Closed-loop steps overwrite theirs in forward().
  void perturb_inputs(double sigma, Rng& rng) {
    in_.template topRows<P>(p_) = clean_p_;
    if (sigma <= 0.0) return;
    for (Eigen::Index b = 0; b < nb_; ++b) {
      const Eigen::Index open = closed_from_[static_cast<std::size_t>(b)];
      for (Eigen::Index t = 0; t < std::min(open, steps_of_[static_cast<std::size_t>(b)]); ++t)
        for (Eigen::Index u = 0; u < p_; ++u) in_(u, t * nb_ + b) += static_cast<S>(sigma * rng.normal());
    }
  }

  Eigen::Index param_count() const { return n1_ + n2_; }
  Eigen::Index windows() const { return nb_; }
  Eigen::Index predictions() const { return predictions_; }
  int p_units() const { return p_; }
  int c_units() const { return c_; }

  // J of eq. (3) for theta (param_count()) and the windows' initial contexts c0 (C x windows).
  S loss(const Eigen::Ref<const Vec>& theta, const Eigen::Ref<const Mat>& c0) {
    load_weights(theta);
    return forward(c0);
  }

  // J, and dJ/dtheta into grad_theta (param_count()) and dJ/dc0 into grad_c0 (C x windows).
  S loss_and_gradient(const Eigen::Ref<const Vec>& theta, const Eigen::Ref<const Mat>& c0,
                      Eigen::Ref<Vec> grad_theta, Eigen::Ref<Mat> grad_c0) {
    load_weights(theta);
    const S j = forward(c0);
    backward(grad_theta, grad_c0);
    return j;
  }

 private:
  using W1Mat = Eigen::Matrix<S, H, Sh::kIn>;     // W1
  using W2Mat = Eigen::Matrix<S, Sh::kOut, H>;    // W2
  using W2tMat = Eigen::Matrix<S, H, Sh::kOut>;   // W2^T
  using W1tMat = Eigen::Matrix<S, Sh::kInPad, H>;  // W1^T, zero rows below
  using DInMat = Eigen::Matrix<S, Sh::kInPad, Eigen::Dynamic>;
  using HVec = Eigen::Matrix<S, H, 1>;
  using OutVec = Eigen::Matrix<S, Sh::kOut, 1>;
  using InMat = Eigen::Matrix<S, Sh::kIn, Eigen::Dynamic>;
  using HMat = Eigen::Matrix<S, H, Eigen::Dynamic>;
  using OutMat = Eigen::Matrix<S, Sh::kOut, Eigen::Dynamic>;
  using PMat = Eigen::Matrix<S, P, Eigen::Dynamic>;
  using HCols = typename HMat::ColsBlockXpr;
  using OutCols = typename OutMat::ColsBlockXpr;

  // dst = a b: unrolled coefficient-based products for the fixed sizes, GEMM otherwise.
  template <typename Dst, typename A, typename B>
  static void multiply(Dst&& dst, const A& a, const B& b) {
    if constexpr (Sh::kFixed) {
      dst.noalias() = a.lazyProduct(b);
    } else {
      dst.noalias() = a * b;
    }
  }

  void load_weights(const Eigen::Ref<const Vec>& theta) {
    if (theta.size() != param_count()) throw std::invalid_argument("Bptt: wrong parameter count");
    // theta = [vec(W1); b1; vec(W2); b2]
    w1_ = Eigen::Map<const W1Mat>(theta.data(), h_, nin_);
    b1_ = Eigen::Map<const HVec>(theta.data() + h_ * nin_, h_);
    w2_ = Eigen::Map<const W2Mat>(theta.data() + n1_, nout_, h_);
    b2_ = Eigen::Map<const OutVec>(theta.data() + n1_ + nout_ * h_, nout_);
    w2t_ = w2_.transpose();
    w1t_.template topRows<Sh::kIn>(nin_) = w1_.transpose();
  }

  S forward(const Eigen::Ref<const Mat>& c0) {
    if (c0.rows() != c_ || c0.cols() != nb_) throw std::invalid_argument("Bptt: c0 must be C x windows");
    for (Eigen::Index t = 0; t < steps_; ++t) {
      const Eigen::Index j0 = t * nb_;
      if (t == 0) {
        in_.template block<C, Eigen::Dynamic>(p_ + 1, 0, c_, nb_) = c0;
      } else {
        // context loop: c_n is the previous step's context output
        in_.template block<C, Eigen::Dynamic>(p_ + 1, j0, c_, nb_) =
            out_.template block<C, Eigen::Dynamic>(p_, j0 - nb_, c_, nb_);
        // closed sensory loop (dotted line of Fig. 5): p_n = p-hat_n
        for (Eigen::Index b = 0; b < nb_; ++b) {
          if (t >= closed_from_[static_cast<std::size_t>(b)])
            in_.template block<P, 1>(0, j0 + b, p_, 1) =
                out_.template block<P, 1>(0, j0 - nb_ + b, p_, 1);
        }
      }
      // eq. (2), hidden layer: h_n = sigma(W1 [p_n; x_n; c_n] + b1)
      multiply(hid_.middleCols(j0, nb_), w1_, in_.middleCols(j0, nb_));
      for (Eigen::Index j = j0; j < j0 + nb_; ++j)
        hid_.col(j) = (hid_.col(j) + b1_).array().logistic().matrix();
      // eq. (2), output layer: [p-hat_{n+1}; c_{n+1}] = sigma(W2 h_n + b2)
      multiply(out_.middleCols(j0, nb_), w2_, hid_.middleCols(j0, nb_));
      for (Eigen::Index j = j0; j < j0 + nb_; ++j)
        out_.col(j) = (out_.col(j) + b2_).array().logistic().matrix();
      // eq. (3): e_{n+1} = p-hat_{n+1} - p_{n+1}, zero past a short window's end
      err_.middleCols(j0, nb_) =
          out_.template block<P, Eigen::Dynamic>(0, j0, p_, nb_) - target_.middleCols(j0, nb_);
      for (Eigen::Index b = 0; b < nb_; ++b) {
        if (t >= steps_of_[static_cast<std::size_t>(b)]) err_.col(j0 + b).setZero();
      }
    }
    // eq. (3): J = 1/2 sum_n |p_n - p-hat_n|^2
    return S(0.5) * err_.squaredNorm();
  }

  void backward(Eigen::Ref<Vec> grad_theta, Eigen::Ref<Mat> grad_c0) {
    if (grad_theta.size() != param_count() || grad_c0.rows() != c_ || grad_c0.cols() != nb_)
      throw std::invalid_argument("Bptt: gradient buffers of the wrong size");
    for (Eigen::Index t = steps_ - 1; t >= 0; --t) {
      const Eigen::Index j0 = t * nb_;
      // dJ/d[p-hat_{n+1}; c_{n+1}]: the error of eq. (3), plus what step n+1's input sends back
      // through the context loop and (closed-loop steps) the sensory loop
      dout_.template topRows<P>(p_) = err_.middleCols(j0, nb_);
      if (t + 1 < steps_) {
        dout_.template bottomRows<C>(c_) = din_.template middleRows<C>(p_ + 1, c_);
        for (Eigen::Index b = 0; b < nb_; ++b) {
          if (t + 1 >= closed_from_[static_cast<std::size_t>(b)])
            dout_.template block<P, 1>(0, b, p_, 1) += din_.template block<P, 1>(0, b, p_, 1);
        }
      } else {
        dout_.template bottomRows<C>(c_).setZero();
      }
      // output deltas, with the sigmoid derivative y (1 - y)
      const OutCols out = out_.middleCols(j0, nb_);
      d2_.middleCols(j0, nb_) = (dout_.array() * out.array() * (S(1) - out.array())).matrix();
      // back through W2: dJ/dh_n = W2^T delta2_n
      multiply(dh_, w2t_, d2_.middleCols(j0, nb_));
      // hidden deltas, with the sigmoid derivative y (1 - y)
      const HCols hid = hid_.middleCols(j0, nb_);
      d1_.middleCols(j0, nb_) = (dh_.array() * hid.array() * (S(1) - hid.array())).matrix();
      // back through W1 to the inputs: dJ/d[p_n; x_n; c_n] = W1^T delta1_n
      multiply(din_, w1t_, d1_.middleCols(j0, nb_));
    }
    // dJ/dc0 of every window: the context rows of the first step's input gradient
    grad_c0 = din_.template middleRows<C>(p_ + 1, c_);
    // dJ/dW1 = sum_n delta1_n [p_n; x_n; c_n]^T,  dJ/db1 = sum_n delta1_n
    Eigen::Map<W1Mat> g_w1(grad_theta.data(), h_, nin_);
    g_w1.noalias() = d1_ * in_.transpose();
    Eigen::Map<HVec> g_b1(grad_theta.data() + h_ * nin_, h_);
    g_b1.noalias() = d1_ * ones_;
    // dJ/dW2 = sum_n delta2_n h_n^T,  dJ/db2 = sum_n delta2_n
    Eigen::Map<W2Mat> g_w2(grad_theta.data() + n1_, nout_, h_);
    g_w2.noalias() = d2_ * hid_.transpose();
    Eigen::Map<OutVec> g_b2(grad_theta.data() + n1_ + nout_ * h_, nout_);
    g_b2.noalias() = d2_ * ones_;
  }

  int p_;
  int c_;
  int h_;
  Eigen::Index nb_;              // windows B: columns of every per-step block
  Eigen::Index nin_ = 0;         // P + 1 + C
  Eigen::Index nin_pad_ = 0;     // rows of W1^T and din_
  Eigen::Index nout_ = 0;        // P + C
  Eigen::Index n1_ = 0;          // size of W1 and b1 in theta
  Eigen::Index n2_ = 0;          // size of W2 and b2 in theta
  Eigen::Index steps_ = 0;       // T: steps of the longest window
  Eigen::Index predictions_ = 0;
  std::vector<Eigen::Index> closed_from_;  // per window: first closed-loop step
  std::vector<Eigen::Index> steps_of_;     // per window: its steps (length - 1)

  PMat clean_p_;   // the sensory rows of in_ as built from the data (no noise)
  W1Mat w1_;
  HVec b1_;
  W2Mat w2_;
  OutVec b2_;
  W2tMat w2t_;
  W1tMat w1t_;
  Vec ones_;       // T B ones: sums over every stored step
  // Per step t, columns t B .. t B + B - 1 (one per window):
  InMat in_;       // [p_n; x_n; c_n]
  HMat hid_;       // h_n
  OutMat out_;     // [p-hat_{n+1}; c_{n+1}]
  PMat target_;    // p_{n+1}
  PMat err_;       // p-hat_{n+1} - p_{n+1}
  OutMat d2_;      // output deltas dJ/d(W2 h_n + b2)
  HMat d1_;        // hidden deltas dJ/d(W1 [p_n; x_n; c_n] + b1)
  // One step, B columns:
  OutMat dout_;    // dJ/d[p-hat_{n+1}; c_{n+1}]
  HMat dh_;        // dJ/dh_n
  DInMat din_;     // dJ/d[p_n; x_n; c_n], zero rows below
};

// Gradient descent with momentum and global-norm clipping, as train() runs it.
struct DescentSettings {
  int iterations = 0;
  double learning_rate = 0.0;
  double momentum = 0.0;
  double clip_norm = 0.0;   // 0 = off
  int report_every = 1;
  bool random_c0 = false;   // fresh uniform [0, 1) contexts every iteration (not learned)
  bool adam = false;        // Adam (Kingma & Ba 2015) instead of momentum
  double beta1 = 0.9;       // Adam: decay of the first-moment estimate
  double beta2 = 0.999;     // Adam: decay of the second-moment estimate
  double weight_decay = 0.0;  // weight_decay * theta added to dJ/dtheta every step (L2)
  double input_noise = 0.0;   // std of the noise on the open-loop sensory inputs, fresh per step
};

// Descends from z = [theta; vec(c0)] (c0 C x windows, learned unless random_c0) in place.
// report(iteration, loss) is called every report_every iterations with J before that step.
// Returns the steps taken: iterations, or fewer when J became non-finite (z then holds the
// state that produced it). Allocates only in its first lines.
template <typename S, typename Kernel, typename Report>
int descend(Kernel& kernel, Eigen::Ref<Eigen::Matrix<S, Eigen::Dynamic, 1>> z,
            const DescentSettings& s, Rng& rng, Report&& report) {
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const Eigen::Index n_theta = kernel.param_count();
  const Eigen::Index c = kernel.c_units();
  const Eigen::Index nb = kernel.windows();
  if (z.size() != n_theta + c * nb) throw std::invalid_argument("descend: z has the wrong size");
  // Trained part of z: the weights, and the c0s unless they are random.
  const Eigen::Index n = s.random_c0 ? n_theta : z.size();
  Vec g = Vec::Zero(z.size());
  Vec v = Vec::Zero(z.size());
  Vec v2 = Vec::Zero(s.adam ? z.size() : 0);  // Adam's second moment
  const S b1 = static_cast<S>(s.beta1), b2 = static_cast<S>(s.beta2);
  constexpr S kAdamEps = S(1e-8);              // keeps the step finite where a gradient stays 0
  S b1t = S(1), b2t = S(1);
  const S lr = static_cast<S>(s.learning_rate);
  const S mu = static_cast<S>(s.momentum);
  const S clip = static_cast<S>(s.clip_norm);
  Eigen::Map<Vec> theta(z.data(), n_theta);
  Eigen::Map<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> c0(z.data() + n_theta, c, nb);
  Eigen::Map<Vec> g_theta(g.data(), n_theta);
  Eigen::Map<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> g_c0(g.data() + n_theta, c, nb);
  for (int it = 0; it < s.iterations; ++it) {
    if (s.random_c0) {
      for (Eigen::Index i = 0; i < c * nb; ++i) c0.data()[i] = static_cast<S>(rng.uniform());
    }
    if (s.input_noise > 0.0) kernel.perturb_inputs(s.input_noise, rng);
    const S loss = kernel.loss_and_gradient(theta, c0, g_theta, g_c0);
    if (s.report_every > 0 && it % s.report_every == 0) report(it, static_cast<double>(loss));
    if (!std::isfinite(loss)) return it;
    // L2 penalty: d/dtheta (weight_decay / 2 |theta|^2)
    if (s.weight_decay > 0.0) g_theta += static_cast<S>(s.weight_decay) * theta;
    // clipping: g = g min(1, clip / |g|)
    const S norm = g.head(n).norm();
    if (clip > S(0) && norm > clip) g.head(n) *= clip / norm;
    if (s.adam) {
      // Adam: m = b1 m + (1 - b1) g, u = b2 u + (1 - b2) g^2, z -= lr m^ / (sqrt(u^) + eps)
      b1t *= b1;
      b2t *= b2;
      v.head(n) = b1 * v.head(n) + (S(1) - b1) * g.head(n);
      v2.head(n) = b2 * v2.head(n) + (S(1) - b2) * g.head(n).cwiseAbs2();
      const S step = lr / (S(1) - b1t);
      const S unbias2 = S(1) / (S(1) - b2t);
      z.head(n).array() -= step * v.head(n).array() / ((v2.head(n).array() * unbias2).sqrt() + kAdamEps);
      continue;
    }
    // momentum: v = mu v - lr g;  z = z + v
    v.head(n) = mu * v.head(n) - lr * g.head(n);
    z.head(n) += v.head(n);
  }
  return s.iterations;
}

}  // namespace situated::rnn::detail
