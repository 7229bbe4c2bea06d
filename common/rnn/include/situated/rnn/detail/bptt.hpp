// The BPTT kernel behind train() and loss_and_gradient(). Every per-step quantity is stored
// row-major with the windows along the rows: row u of a step's block holds unit u of every window,
// padded with zero lanes to a whole number of SIMD packets (kLanes). A time step of the whole
// batch is then two small matrix products forward and two backward whose inner loops run along
// the windows in full packets, with no scalar tail whatever the layer sizes; the weight gradients
// are dot products of whole rows over all stored steps at the end. The padding lanes carry no
// error, so they add nothing to J or to any gradient. All buffers are allocated in the
// constructor; loss() and loss_and_gradient() allocate nothing.
//
// Header-only (templates): instantiated by train.cpp for float and double, for the paper's net
// with compile-time sizes (P = 5, C = 4, H = 12: fixed-size unrolled products) and for any size
// (Eigen::Dynamic). Uses only the inline parts of the public headers.
//
// Everything here sits in the inline namespace SITUATED_RNN_ISA (default: generic). A translation
// unit compiled for another instruction set (train_avx2.cpp) defines it to its own name before
// including this header, so that its instantiations never share a symbol with the generic ones.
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

#ifndef SITUATED_RNN_ISA
#define SITUATED_RNN_ISA generic
#endif

namespace situated::rnn::detail {
inline namespace SITUATED_RNN_ISA {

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
};

// Windows per step block are padded to a multiple of this (whole SSE and AVX packets).
inline constexpr Eigen::Index kLanes = 8;

// sum_i a_i b_i, and sum_i a_i, in one fixed order (packets from a_0 on, then the tail):
// Eigen's own reductions start at the first packet-aligned element, which with packets wider
// than malloc's alignment would make the rounding, and so a training, depend on the addresses.
template <typename S>
S dot_in_order(const S* a, const S* b, Eigen::Index n) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int kSize = Eigen::internal::packet_traits<S>::size;
  namespace ei = Eigen::internal;
  Packet acc = ei::pset1<Packet>(S(0));
  Eigen::Index i = 0;
  for (; i + kSize <= n; i += kSize) acc = ei::pmadd(ei::ploadu<Packet>(a + i), ei::ploadu<Packet>(b + i), acc);
  S sum = ei::predux(acc);
  for (; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

template <typename S>
S sum_in_order(const S* a, Eigen::Index n) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int kSize = Eigen::internal::packet_traits<S>::size;
  namespace ei = Eigen::internal;
  Packet acc = ei::pset1<Packet>(S(0));
  Eigen::Index i = 0;
  for (; i + kSize <= n; i += kSize) acc = ei::padd(ei::ploadu<Packet>(a + i), acc);
  S sum = ei::predux(acc);
  for (; i < n; ++i) sum += a[i];
  return sum;
}

// y = w x (+ bias), or sigma(w x + bias) with kLogistic: w is r x k row-major, x has k rows of n lanes (n a multiple of kLanes, rows
// ldx apart), y r rows of n lanes (ldy apart). Register-blocked: kBlockRows rows of y times
// kLanes lanes are summed in SIMD registers over k, one independent chain per lane and row, in
// the order k = 0, 1, ... (no sum is reordered). R and K, when known at compile time, unroll.
template <typename S, int R, int K, bool kLogistic>
void multiply_lanes(const S* w, Eigen::Index r, Eigen::Index k, const S* x, Eigen::Index ldx, S* y,
                    Eigen::Index ldy, Eigen::Index n, const S* bias) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int kSize = Eigen::internal::packet_traits<S>::size;
  static_assert(kLanes % kSize == 0, "kLanes must be whole packets");
  constexpr int kPackets = static_cast<int>(kLanes) / kSize;
  constexpr int kBlockRows = 4;
  namespace ei = Eigen::internal;
  const Eigen::Index rows = R != Eigen::Dynamic ? R : r;
  const Eigen::Index inner = K != Eigen::Dynamic ? K : k;
  const auto finish = [](const Packet& v) {
    if constexpr (kLogistic) {
      return ei::scalar_logistic_op<S>().packetOp(v);
    } else {
      return v;
    }
  };
  const Eigen::Index full = rows / kBlockRows * kBlockRows;  // rows in whole blocks
  for (Eigen::Index b = 0; b < n; b += kLanes) {
    for (Eigen::Index i = 0; i < full; i += kBlockRows) {
      Packet acc[kBlockRows][kPackets];
      for (int q = 0; q < kBlockRows; ++q)
        for (int l = 0; l < kPackets; ++l) acc[q][l] = ei::pset1<Packet>(bias != nullptr ? bias[i + q] : S(0));
      for (Eigen::Index kk = 0; kk < inner; ++kk) {
        Packet xs[kPackets];
        for (int l = 0; l < kPackets; ++l) xs[l] = ei::ploadu<Packet>(x + kk * ldx + b + l * kSize);
        for (int q = 0; q < kBlockRows; ++q) {
          const Packet wv = ei::pset1<Packet>(w[(i + q) * inner + kk]);
          for (int l = 0; l < kPackets; ++l) acc[q][l] = ei::pmadd(wv, xs[l], acc[q][l]);
        }
      }
      for (int q = 0; q < kBlockRows; ++q)
        for (int l = 0; l < kPackets; ++l) ei::pstoreu(y + (i + q) * ldy + b + l * kSize, finish(acc[q][l]));
    }
    for (Eigen::Index i = full; i < rows; ++i) {
      Packet acc[kPackets];
      for (int l = 0; l < kPackets; ++l) acc[l] = ei::pset1<Packet>(bias != nullptr ? bias[i] : S(0));
      for (Eigen::Index kk = 0; kk < inner; ++kk) {
        const Packet wv = ei::pset1<Packet>(w[i * inner + kk]);
        for (int l = 0; l < kPackets; ++l)
          acc[l] = ei::pmadd(wv, ei::ploadu<Packet>(x + kk * ldx + b + l * kSize), acc[l]);
      }
      for (int l = 0; l < kPackets; ++l) ei::pstoreu(y + i * ldy + b + l * kSize, finish(acc[l]));
    }
  }
}

// g = d x^T, g r x k column-major (leading dimension r): d has r rows and x k rows of n lanes (n
// a multiple of kLanes, rows ld apart). Each g(i, j) is a dot product of two whole rows, summed
// in one SIMD register per (i, j) and reduced at the end.
template <typename S, int R, int K>
void multiply_rows_transposed(const S* d, Eigen::Index r, const S* x, Eigen::Index k, Eigen::Index ld,
                              Eigen::Index n, S* g) {
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  constexpr int kSize = Eigen::internal::packet_traits<S>::size;
  namespace ei = Eigen::internal;
  constexpr int kBlockD = 2, kBlockX = 4;
  const Eigen::Index rows = R != Eigen::Dynamic ? R : r;
  const Eigen::Index cols = K != Eigen::Dynamic ? K : k;
  const auto one = [d, x, ld, n, g, rows](Eigen::Index i, Eigen::Index j) {
    Packet acc = ei::pset1<Packet>(S(0));
    const S* di = d + i * ld;
    const S* xj = x + j * ld;
    for (Eigen::Index c = 0; c < n; c += kSize) acc = ei::pmadd(ei::ploadu<Packet>(di + c), ei::ploadu<Packet>(xj + c), acc);
    g[j * rows + i] = ei::predux(acc);
  };
  const Eigen::Index full_d = rows / kBlockD * kBlockD, full_x = cols / kBlockX * kBlockX;
  for (Eigen::Index i = 0; i < full_d; i += kBlockD) {
    for (Eigen::Index j = 0; j < full_x; j += kBlockX) {
      Packet acc[kBlockD][kBlockX];
      for (int a = 0; a < kBlockD; ++a)
        for (int b = 0; b < kBlockX; ++b) acc[a][b] = ei::pset1<Packet>(S(0));
      for (Eigen::Index c = 0; c < n; c += kSize) {
        Packet ds[kBlockD];
        for (int a = 0; a < kBlockD; ++a) ds[a] = ei::ploadu<Packet>(d + (i + a) * ld + c);
        for (int b = 0; b < kBlockX; ++b) {
          const Packet xv = ei::ploadu<Packet>(x + (j + b) * ld + c);
          for (int a = 0; a < kBlockD; ++a) acc[a][b] = ei::pmadd(ds[a], xv, acc[a][b]);
        }
      }
      for (int a = 0; a < kBlockD; ++a)
        for (int b = 0; b < kBlockX; ++b) g[(j + b) * rows + i + a] = ei::predux(acc[a][b]);
    }
    for (Eigen::Index j = full_x; j < cols; ++j)
      for (int a = 0; a < kBlockD; ++a) one(i + a, j);
  }
  for (Eigen::Index i = full_d; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) one(i, j);
}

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
    bp_ = (nb_ + kLanes - 1) / kLanes * kLanes;
    cols_ = steps_ * bp_;
    const Eigen::Index cols = cols_;

    w1_.resize(h_, nin_);
    b1_.resize(h_);
    w2_.resize(nout_, h_);
    b2_.resize(nout_);
    w2t_.resize(h_, nout_);
    w1t_.resize(nin_, h_);
    in_.setZero(nin_, cols);
    open_p_.setZero(p_, cols);
    clean_p_.setZero(p_, cols);
    closed_.setZero(cols);
    valid_.setZero(cols);
    hid_.setZero(h_, cols);
    out_.setZero(nout_, cols);
    target_.setZero(p_, cols);
    err_.setZero(p_, cols);
    d2_.setZero(nout_, cols);
    d1_.setZero(h_, cols);
    dout_.setZero(nout_, bp_);
    dh_.setZero(h_, bp_);
    din_.setZero(nin_, bp_);

    // The constant part of every step's input: x_n and the actual p_n of the open-loop steps;
    // the targets p_{n+1}; which lanes feed their prediction back and which carry an error.
    // Steps past a short window's end, and the padding lanes, stay zero.
    for (Eigen::Index b = 0; b < nb_; ++b) {
      const WindowPlan& w = plan[static_cast<std::size_t>(b)];
      for (Eigen::Index t = 0; t < steps_; ++t) {
        const Eigen::Index j = t * bp_ + b;
        closed_(j) = t >= w.actual_inputs ? S(1) : S(0);
        if (t >= w.length - 1) continue;
        valid_(j) = S(1);
        in_(p_, j) = static_cast<S>(data.x(w.start + t));
        if (t < w.actual_inputs) clean_p_.col(j) = data.p.col(w.start + t).cast<S>();
        target_.col(j) = data.p.col(w.start + t + 1).cast<S>();
      }
    }
    open_p_ = clean_p_;
  }

  // The actual p fed in at the open-loop steps, each unit plus fresh Gaussian noise of standard
  // deviation sigma (0: the clean inputs again). Closed-loop steps take theirs in forward().
  void perturb_inputs(double sigma, Rng& rng) {
    open_p_ = clean_p_;
    if (sigma <= 0.0) return;
    for (Eigen::Index b = 0; b < nb_; ++b) {
      const Eigen::Index open = closed_from_[static_cast<std::size_t>(b)];
      for (Eigen::Index t = 0; t < std::min(open, steps_of_[static_cast<std::size_t>(b)]); ++t)
        for (Eigen::Index u = 0; u < p_; ++u) open_p_(u, t * bp_ + b) += static_cast<S>(sigma * rng.normal());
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
  static constexpr int kRowMajor = Eigen::RowMajor;
  // Weights row-major: a product W X then runs along the rows of X (the windows).
  using W1Mat = Eigen::Matrix<S, H, Sh::kIn, kRowMajor>;    // W1
  using W2Mat = Eigen::Matrix<S, Sh::kOut, H, kRowMajor>;   // W2
  using W2tMat = Eigen::Matrix<S, H, Sh::kOut, kRowMajor>;  // W2^T
  using W1tMat = Eigen::Matrix<S, Sh::kIn, H, kRowMajor>;   // W1^T
  using W1Theta = Eigen::Matrix<S, H, Sh::kIn>;              // W1 as theta stores it
  using W2Theta = Eigen::Matrix<S, Sh::kOut, H>;             // W2 as theta stores it
  using HVec = Eigen::Matrix<S, H, 1>;
  using OutVec = Eigen::Matrix<S, Sh::kOut, 1>;
  using InMat = Eigen::Matrix<S, Sh::kIn, Eigen::Dynamic, kRowMajor>;
  using HMat = Eigen::Matrix<S, H, Eigen::Dynamic, kRowMajor>;
  using OutMat = Eigen::Matrix<S, Sh::kOut, Eigen::Dynamic, kRowMajor>;
  using PMat = Eigen::Matrix<S, P, Eigen::Dynamic, kRowMajor>;
  using Lanes = Eigen::Matrix<S, 1, Eigen::Dynamic>;

  void load_weights(const Eigen::Ref<const Vec>& theta) {
    if (theta.size() != param_count()) throw std::invalid_argument("Bptt: wrong parameter count");
    // theta = [vec(W1); b1; vec(W2); b2]
    const Eigen::Map<const W1Theta> w1(theta.data(), h_, nin_);
    const Eigen::Map<const W2Theta> w2(theta.data() + n1_, nout_, h_);
    w1_ = w1;
    b1_ = Eigen::Map<const HVec>(theta.data() + h_ * nin_, h_);
    w2_ = w2;
    b2_ = Eigen::Map<const OutVec>(theta.data() + n1_ + nout_ * h_, nout_);
    w2t_ = w2.transpose();
    w1t_ = w1.transpose();
  }

  S forward(const Eigen::Ref<const Mat>& c0) {
    if (c0.rows() != c_ || c0.cols() != nb_) throw std::invalid_argument("Bptt: c0 must be C x windows");
    for (Eigen::Index t = 0; t < steps_; ++t) {
      const Eigen::Index j0 = t * bp_;
      auto in = in_.middleCols(j0, bp_);
      if (t == 0) {
        in.template middleRows<P>(0, p_) = open_p_.middleCols(j0, bp_);
        in.template middleRows<C>(p_ + 1, c_).leftCols(nb_) = c0;
      } else {
        const auto prev = out_.middleCols(j0 - bp_, bp_);
        // closed sensory loop (dotted line of Fig. 5): p_n = p-hat_n where the lane is closed
        for (Eigen::Index u = 0; u < p_; ++u)
          in.row(u) = open_p_.row(u).segment(j0, bp_) + closed_.segment(j0, bp_).cwiseProduct(prev.row(u));
        // context loop: c_n is the previous step's context output
        in.template middleRows<C>(p_ + 1, c_) = prev.template middleRows<C>(p_, c_);
      }
      // eq. (2), hidden layer: h_n = sigma(W1 [p_n; x_n; c_n] + b1)
      multiply_lanes<S, H, Sh::kIn, true>(w1_.data(), h_, nin_, in_.data() + j0, cols_, hid_.data() + j0, cols_,
                                          bp_, b1_.data());
      // eq. (2), output layer: [p-hat_{n+1}; c_{n+1}] = sigma(W2 h_n + b2)
      const auto out = out_.middleCols(j0, bp_);
      multiply_lanes<S, Sh::kOut, H, true>(w2_.data(), nout_, h_, hid_.data() + j0, cols_, out_.data() + j0,
                                           cols_, bp_, b2_.data());
      // eq. (3): e_{n+1} = p-hat_{n+1} - p_{n+1}, zero past a short window's end and in the padding
      for (Eigen::Index u = 0; u < p_; ++u)
        err_.row(u).segment(j0, bp_) =
            (out.row(u) - target_.row(u).segment(j0, bp_)).cwiseProduct(valid_.segment(j0, bp_));
    }
    // eq. (3): J = 1/2 sum_n |p_n - p-hat_n|^2
    return S(0.5) * dot_in_order(err_.data(), err_.data(), err_.size());
  }

  void backward(Eigen::Ref<Vec> grad_theta, Eigen::Ref<Mat> grad_c0) {
    if (grad_theta.size() != param_count() || grad_c0.rows() != c_ || grad_c0.cols() != nb_)
      throw std::invalid_argument("Bptt: gradient buffers of the wrong size");
    for (Eigen::Index t = steps_ - 1; t >= 0; --t) {
      const Eigen::Index j0 = t * bp_;
      // dJ/d[p-hat_{n+1}; c_{n+1}]: the error of eq. (3), plus what step n+1's input sends back
      // through the context loop and (closed lanes) the sensory loop
      if (t + 1 < steps_) {
        const Eigen::Index j1 = j0 + bp_;
        for (Eigen::Index u = 0; u < p_; ++u)
          dout_.row(u) = err_.row(u).segment(j0, bp_) + closed_.segment(j1, bp_).cwiseProduct(din_.row(u));
        dout_.template middleRows<C>(p_, c_) = din_.template middleRows<C>(p_ + 1, c_);
      } else {
        dout_.template topRows<P>(p_) = err_.middleCols(j0, bp_);
        dout_.template middleRows<C>(p_, c_).setZero();
      }
      // output deltas, with the sigmoid derivative y (1 - y)
      const auto out = out_.middleCols(j0, bp_);
      auto d2 = d2_.middleCols(j0, bp_);
      d2 = (dout_.array() * out.array() * (S(1) - out.array())).matrix();
      // back through W2: dJ/dh_n = W2^T delta2_n
      multiply_lanes<S, H, Sh::kOut, false>(w2t_.data(), h_, nout_, d2_.data() + j0, cols_, dh_.data(), bp_, bp_,
                                     nullptr);
      // hidden deltas, with the sigmoid derivative y (1 - y)
      const auto hid = hid_.middleCols(j0, bp_);
      auto d1 = d1_.middleCols(j0, bp_);
      d1 = (dh_.array() * hid.array() * (S(1) - hid.array())).matrix();
      // back through W1 to the inputs: dJ/d[p_n; x_n; c_n] = W1^T delta1_n
      multiply_lanes<S, Sh::kIn, H, false>(w1t_.data(), nin_, h_, d1_.data() + j0, cols_, din_.data(), bp_, bp_,
                                    nullptr);
    }
    // dJ/dc0 of every window: the context rows of the first step's input gradient
    grad_c0 = din_.template middleRows<C>(p_ + 1, c_).leftCols(nb_);
    // dJ/dW1 = sum_n delta1_n [p_n; x_n; c_n]^T,  dJ/db1 = sum_n delta1_n
    Eigen::Map<W1Theta> g_w1(grad_theta.data(), h_, nin_);
    multiply_rows_transposed<S, H, Sh::kIn>(d1_.data(), h_, in_.data(), nin_, cols_, cols_, g_w1.data());
    Eigen::Map<HVec> g_b1(grad_theta.data() + h_ * nin_, h_);
    for (Eigen::Index i = 0; i < h_; ++i) g_b1(i) = sum_in_order(d1_.data() + i * cols_, cols_);
    // dJ/dW2 = sum_n delta2_n h_n^T,  dJ/db2 = sum_n delta2_n
    Eigen::Map<W2Theta> g_w2(grad_theta.data() + n1_, nout_, h_);
    multiply_rows_transposed<S, Sh::kOut, H>(d2_.data(), nout_, hid_.data(), h_, cols_, cols_, g_w2.data());
    Eigen::Map<OutVec> g_b2(grad_theta.data() + n1_ + nout_ * h_, nout_);
    for (Eigen::Index i = 0; i < nout_; ++i) g_b2(i) = sum_in_order(d2_.data() + i * cols_, cols_);
  }

  int p_;
  int c_;
  int h_;
  Eigen::Index nb_;              // windows B
  Eigen::Index bp_ = 0;          // B padded to whole kLanes: columns of every per-step block
  Eigen::Index cols_ = 0;        // T B': columns of every stored matrix
  Eigen::Index nin_ = 0;         // P + 1 + C
  Eigen::Index nout_ = 0;        // P + C
  Eigen::Index n1_ = 0;          // size of W1 and b1 in theta
  Eigen::Index n2_ = 0;          // size of W2 and b2 in theta
  Eigen::Index steps_ = 0;       // T: steps of the longest window
  Eigen::Index predictions_ = 0;
  std::vector<Eigen::Index> closed_from_;  // per window: first closed-loop step
  std::vector<Eigen::Index> steps_of_;     // per window: its steps (length - 1)

  W1Mat w1_;
  HVec b1_;
  W2Mat w2_;
  OutVec b2_;
  W2tMat w2t_;
  W1tMat w1t_;
  // Per step t, columns t B' .. t B' + B' - 1 (one per window, then the padding):
  PMat clean_p_;   // the actual p_n of the open-loop steps as built from the data, else 0
  PMat open_p_;    // the same plus the input noise of this iteration
  Lanes closed_;   // 1 where p_n is the prediction p-hat_n (closed loop), else 0
  Lanes valid_;    // 1 where the window has this step, else 0
  InMat in_;       // [p_n; x_n; c_n]
  HMat hid_;       // h_n
  OutMat out_;     // [p-hat_{n+1}; c_{n+1}]
  PMat target_;    // p_{n+1}
  PMat err_;       // p-hat_{n+1} - p_{n+1}
  OutMat d2_;      // output deltas dJ/d(W2 h_n + b2)
  HMat d1_;        // hidden deltas dJ/d(W1 [p_n; x_n; c_n] + b1)
  // One step, B' columns:
  OutMat dout_;    // dJ/d[p-hat_{n+1}; c_{n+1}]
  HMat dh_;        // dJ/dh_n
  InMat din_;      // dJ/d[p_n; x_n; c_n]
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
    const S norm = std::sqrt(dot_in_order(g.data(), g.data(), n));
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

}  // namespace SITUATED_RNN_ISA
}  // namespace situated::rnn::detail
