// The planner's kernel (not an API): the forward model unrolled into a cascade of tau_max steps in
// closed-loop mode (section 4.2), its forward and backward passes, and the cost of eq. (4) on it.
// All buffers are allocated in the constructors; forward(), select_tau(), gradient() and terms()
// allocate nothing. Header-only so that tests/common/plan/plan_no_alloc_test.cpp can compile it
// under Eigen's run-time allocation check; it depends on nothing but Eigen and config.hpp.
//
// The paper's net (P = 5, C = 4, H = 12) gets compile-time sizes (unrolled lazy products); any
// other size runs the same code with dynamic sizes. The logistic is detail/logistic.hpp's.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/detail/logistic.hpp"
#include "situated/plan/types.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

namespace situated::plan::detail {

using ConstPMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// log(1 + e^z) without overflow.
inline double softplus(double z) { return std::max(z, 0.0) + std::log1p(std::exp(-std::abs(z))); }

// eq. (4), one unit of E_m: e_m(x) = -int_0^x [phi((u - 0.5) / T) - u] du
//   = x^2 / 2 - T [softplus((x - 0.5) / T) - softplus(-0.5 / T)];  e_m(0) = e_m(1) = 0, e_m >= 0.
inline double binarisation_energy(double x, double temperature) {
  return 0.5 * x * x -
         temperature * (softplus((x - 0.5) / temperature) - softplus(-0.5 / temperature));
}

// eq. (5), third term: d e_m / dx = -(phi((x - 0.5) / T) - x), so -mu de_m/dx is the binarisation
// force mu (phi - x).
inline double binarisation_gradient(double x, double temperature) {
  return x - logistic_scalar((x - 0.5) / temperature);
}

// The value that enters the network for the motor unit x (MotorInput), and its derivative.
inline double motor_input(double x, const CostConfig& cfg, double& derivative) {
  switch (cfg.motor_input) {
    case MotorInput::kClip:
      if (x < 0.0) {
        derivative = 0.0;
        return 0.0;
      }
      if (x > 1.0) {
        derivative = 0.0;
        return 1.0;
      }
      derivative = 1.0;
      return x;
    case MotorInput::kSquash: {
      const double a = cfg.squash_gain;
      const double s = 0.5 / std::tanh(0.5 * a);
      const double th = std::tanh(a * (x - 0.5));
      derivative = s * a * (1.0 - th * th);
      return 0.5 + s * th;
    }
    case MotorInput::kRaw:
      break;
  }
  derivative = 1.0;
  return x;
}

// The network unrolled over `steps` closed-loop steps: step n takes [p-hat_n; xin_n; c_n]
// (p-hat_0 = p_0) and gives [p-hat_{n+1}; c_{n+1}] (eq. 2).
class CascadeKernel {
 public:
  virtual ~CascadeKernel() = default;
  virtual int steps() const = 0;
  virtual int p_units() const = 0;
  // Runs steps 0..count-1 with network inputs xin_0..xin_{count-1} (xin.size() >= count).
  virtual void forward(const Eigen::Ref<const Eigen::VectorXd>& xin, int count) = 0;
  // P x steps: column n is p-hat_{n+1} of the last forward() (valid up to its count).
  virtual ConstPMap predicted() const = 0;
  // C x steps: column n is c_{n+1} of the last forward().
  virtual ConstPMap contexts() const = 0;
  // Back-propagation through steps tau-1..0 of the last forward() (count >= tau): seed column n
  // (P x steps) is the explicit dE/dp-hat_{n+1}, context_seed (C, or empty: none) the explicit
  // dE/dc_tau; grad_xin(n) receives dE/dxin_n for n < tau and 0 after.
  virtual void backward(int tau, const Eigen::Ref<const Eigen::MatrixXd>& seed,
                        const Eigen::Ref<const Eigen::VectorXd>& context_seed,
                        Eigen::Ref<Eigen::VectorXd> grad_xin) = 0;
};

template <int P, int C, int H>
class Cascade final : public CascadeKernel {
  static constexpr bool kFixed = P != Eigen::Dynamic;
  static_assert((P == Eigen::Dynamic) == (C == Eigen::Dynamic) &&
                    (P == Eigen::Dynamic) == (H == Eigen::Dynamic),
                "P, C and H are all fixed or all Dynamic");
  static constexpr int kIn = kFixed ? P + 1 + C : Eigen::Dynamic;  // [p; x; c]
  static constexpr int kOut = kFixed ? P + C : Eigen::Dynamic;     // [p; c]
  using W1Mat = Eigen::Matrix<double, H, kIn>;
  using W1tMat = Eigen::Matrix<double, kIn, H>;
  using W2Mat = Eigen::Matrix<double, kOut, H>;
  using W2tMat = Eigen::Matrix<double, H, kOut>;
  using HVec = Eigen::Matrix<double, H, 1>;
  using InVec = Eigen::Matrix<double, kIn, 1>;
  using OutVec = Eigen::Matrix<double, kOut, 1>;
  using PVec = Eigen::Matrix<double, P, 1>;
  using CVec = Eigen::Matrix<double, C, 1>;
  using InMat = Eigen::Matrix<double, kIn, Eigen::Dynamic>;
  using HMat = Eigen::Matrix<double, H, Eigen::Dynamic>;
  using OutMat = Eigen::Matrix<double, kOut, Eigen::Dynamic>;

 public:
  // w1 H x (P+1+C), b1 H, w2 (P+C) x H, b2 P+C (the layout of rnn::ForwardModel), p0 P, c0 C.
  Cascade(int p, int c, int h, const Eigen::Ref<const Eigen::MatrixXd>& w1,
          const Eigen::Ref<const Eigen::VectorXd>& b1, const Eigen::Ref<const Eigen::MatrixXd>& w2,
          const Eigen::Ref<const Eigen::VectorXd>& b2, const Eigen::Ref<const Eigen::VectorXd>& p0,
          const Eigen::Ref<const Eigen::VectorXd>& c0, int steps)
      : p_(p), c_(c), h_(h), steps_(steps) {
    if (p <= 0 || c <= 0 || h <= 0 || steps <= 0)
      throw std::invalid_argument("plan::Cascade: sizes and steps must be positive");
    if constexpr (kFixed) {
      if (p != P || c != C || h != H)
        throw std::invalid_argument("plan::Cascade: sizes differ from the kernel's");
    }
    const Eigen::Index nin = p + 1 + c;
    const Eigen::Index nout = p + c;
    if (w1.rows() != h || w1.cols() != nin || b1.size() != h || w2.rows() != nout ||
        w2.cols() != h || b2.size() != nout || p0.size() != p || c0.size() != c)
      throw std::invalid_argument("plan::Cascade: weights or initial state of the wrong size");
    w1_ = w1;
    b1_ = b1;
    w2_ = w2;
    b2_ = b2;
    w1t_ = w1_.transpose();
    w2t_ = w2_.transpose();
    p0_ = p0;
    c0_ = c0;
    in_.setZero(nin, steps);
    hid_.setZero(h, steps);
    out_.setZero(nout, steps);
    a1_.setZero(h);
    a2_.setZero(nout);
    dout_.setZero(nout);
    d2_.setZero(nout);
    dh_.setZero(h);
    d1_.setZero(h);
    din_.setZero(nin);
  }

  int steps() const override { return steps_; }
  int p_units() const override { return p_; }

  void forward(const Eigen::Ref<const Eigen::VectorXd>& xin, int count) override {
    for (Eigen::Index s = 0; s < count; ++s) {
      // closed loop (Fig. 5, dotted line): the input of step n is p-hat_n and c_n, (p_0, c_0) at n = 0
      if (s == 0) {
        in_.col(0).template head<P>(p_) = p0_;
        in_.col(0).template segment<C>(p_ + 1, c_) = c0_;
      } else {
        in_.col(s).template head<P>(p_) = out_.col(s - 1).template head<P>(p_);
        in_.col(s).template segment<C>(p_ + 1, c_) = out_.col(s - 1).template segment<C>(p_, c_);
      }
      in_(p_, s) = xin(s);
      // eq. (2), hidden layer: h_n = sigma(W1 [p_n; x_n; c_n] + b1)
      a1_.noalias() = w1_.lazyProduct(in_.col(s));
      hid_.col(s) = a1_ + b1_;
      logistic_inplace(hid_.col(s).data(), h_);
      // eq. (2), output layer: [p-hat_{n+1}; c_{n+1}] = sigma(W2 h_n + b2)
      a2_.noalias() = w2_.lazyProduct(hid_.col(s));
      out_.col(s) = a2_ + b2_;
      logistic_inplace(out_.col(s).data(), p_ + c_);
    }
  }

  ConstPMap predicted() const override {
    return ConstPMap(out_.data(), p_, steps_, Eigen::OuterStride<>(out_.rows()));
  }
  ConstPMap contexts() const override {
    return ConstPMap(out_.data() + p_, c_, steps_, Eigen::OuterStride<>(out_.rows()));
  }

  void backward(int tau, const Eigen::Ref<const Eigen::MatrixXd>& seed,
                const Eigen::Ref<const Eigen::VectorXd>& context_seed,
                Eigen::Ref<Eigen::VectorXd> grad_xin) override {
    grad_xin.setZero();
    for (Eigen::Index s = tau - 1; s >= 0; --s) {
      // dE/d[p-hat_{n+1}; c_{n+1}]: the explicit term, plus what step n+1's input sends back
      // through the sensory loop and the context loop
      dout_.template head<P>(p_) = seed.col(s);
      if (s + 1 < tau) {
        dout_.template head<P>(p_) += din_.template head<P>(p_);
        dout_.template segment<C>(p_, c_) = din_.template segment<C>(p_ + 1, c_);
      } else if (context_seed.size() == c_) {
        dout_.template segment<C>(p_, c_) = context_seed;  // a goal context: dE/dc_tau
      } else {
        dout_.template segment<C>(p_, c_).setZero();
      }
      // output deltas, with the sigmoid derivative y (1 - y)
      d2_ = (dout_.array() * out_.col(s).array() * (1.0 - out_.col(s).array())).matrix();
      // back through W2: dE/dh_n = W2^T delta2_n
      dh_.noalias() = w2t_.lazyProduct(d2_);
      // hidden deltas, with the sigmoid derivative h (1 - h)
      d1_ = (dh_.array() * hid_.col(s).array() * (1.0 - hid_.col(s).array())).matrix();
      // back through W1: dE/d[p_n; x_n; c_n] = W1^T delta1_n
      din_.noalias() = w1t_.lazyProduct(d1_);
      grad_xin(s) = din_(p_);
    }
  }

 private:
  int p_;
  int c_;
  int h_;
  int steps_;
  W1Mat w1_;
  HVec b1_;
  W2Mat w2_;
  OutVec b2_;
  W1tMat w1t_;
  W2tMat w2t_;
  PVec p0_;
  CVec c0_;
  InMat in_;    // column n: [p-hat_n; xin_n; c_n]
  HMat hid_;    // column n: h_n
  OutMat out_;  // column n: [p-hat_{n+1}; c_{n+1}]
  HVec a1_;     // pre-activations of one step
  OutVec a2_;
  OutVec dout_;  // dE/d[p-hat_{n+1}; c_{n+1}]
  OutVec d2_;    // output deltas
  HVec dh_;      // dE/dh_n
  HVec d1_;      // hidden deltas
  InVec din_;    // dE/d[p_n; x_n; c_n]
};

// The cascade for the given sizes: compile-time sizes for the paper's net (5, 4, 12), dynamic else.
inline std::unique_ptr<CascadeKernel> make_cascade(
    int p, int c, int h, const Eigen::Ref<const Eigen::MatrixXd>& w1,
    const Eigen::Ref<const Eigen::VectorXd>& b1, const Eigen::Ref<const Eigen::MatrixXd>& w2,
    const Eigen::Ref<const Eigen::VectorXd>& b2, const Eigen::Ref<const Eigen::VectorXd>& p0,
    const Eigen::Ref<const Eigen::VectorXd>& c0, int steps) {
  if (p == 5 && c == 4 && h == 12)
    return std::make_unique<Cascade<5, 4, 12>>(p, c, h, w1, b1, w2, b2, p0, c0, steps);
  return std::make_unique<Cascade<Eigen::Dynamic, Eigen::Dynamic, Eigen::Dynamic>>(
      p, c, h, w1, b1, w2, b2, p0, c0, steps);
}

// The unit weights of E_g in eq. (4): 1, the travel-distance unit goal_distance_weight.
inline Eigen::VectorXd goal_unit_weights(int p, const CostConfig& cfg) {
  Eigen::VectorXd w = Eigen::VectorXd::Ones(p);
  w(cfg.distance_unit) = cfg.goal_distance_weight;
  return w;
}

// eq. (4): E_g = 1/2 sum_i w_i (p-hat_i - p_d,i)^2 of one prediction; beyond the paper
// + w_c / 2 |c - c_d|^2, the goal's context (w_c = 0 or an empty c_d: the paper's E_g).
inline double goal_energy(const Eigen::Ref<const Eigen::VectorXd>& p, const Eigen::Ref<const Eigen::VectorXd>& goal,
                          const Eigen::Ref<const Eigen::VectorXd>& weights, const Eigen::Ref<const Eigen::VectorXd>& c,
                          const Eigen::Ref<const Eigen::VectorXd>& goal_context, double context_weight) {
  double e = 0.5 * (weights.array() * (p - goal).array().square()).sum();
  if (context_weight > 0.0 && goal_context.size() != 0) e += 0.5 * context_weight * (c - goal_context).squaredNorm();
  return e;
}

// The cost of eq. (4) on a cascade, for a goal p_d (and, beyond the paper, a goal context c_d:
// empty for none). The config is assumed valid.
class CostCore {
 public:
  CostCore(std::unique_ptr<CascadeKernel> kernel, const CostConfig& config,
           const Eigen::Ref<const Eigen::VectorXd>& goal,
           const Eigen::Ref<const Eigen::VectorXd>& goal_context = Eigen::VectorXd())
      : kernel_(std::move(kernel)), cfg_(config), goal_(goal), goal_context_(goal_context) {
    const int k = kernel_->steps();
    const int p = kernel_->p_units();
    if (goal_.size() != p) throw std::invalid_argument("plan::CostCore: goal of the wrong size");
    if (goal_context_.size() != 0 && goal_context_.size() != kernel_->contexts().rows())
      throw std::invalid_argument("plan::CostCore: goal context of the wrong size");
    use_context_ = goal_context_.size() != 0 && cfg_.goal_context_weight > 0.0;
    context_seed_.setZero(use_context_ ? goal_context_.size() : 0);
    if (cfg_.distance_unit < 0 || cfg_.distance_unit >= p)
      throw std::invalid_argument("plan::CostCore: distance_unit outside p");
    goal_w_ = goal_unit_weights(p, cfg_);
    xin_.setZero(k);
    dxin_.setZero(k);
    goal_terms_.setZero(k);
    distance_cum_.setZero(k);
    binarisation_cum_.setZero(k);
    criterion_.setZero(k);
    seed_.setZero(p, k);
    grad_xin_.setZero(k);
    x_.setZero(k);
  }

  int steps() const { return kernel_->steps(); }
  int p_units() const { return kernel_->p_units(); }
  const CostConfig& config() const { return cfg_; }
  ConstPMap predicted() const { return kernel_->predicted(); }
  const Eigen::VectorXd& criterion() const { return criterion_; }
  int forwarded() const { return count_; }

  // The cascade at motor units x_0..x_{count-1} (count <= steps, default all): the network
  // inputs, the predictions, and for tau = 1..count the goal term, the cumulative distance term
  // and the tau rule's criterion (entry tau - 1).
  void forward(const Eigen::Ref<const Eigen::VectorXd>& x, int count = -1) {
    const int k = count < 0 ? steps() : count;
    count_ = k;
    for (Eigen::Index n = 0; n < k; ++n) {
      x_(n) = x(n);
      xin_(n) = motor_input(x(n), cfg_, dxin_(n));
    }
    kernel_->forward(xin_, k);
    const ConstPMap pred = kernel_->predicted();
    const ConstPMap contexts = kernel_->contexts();
    const Eigen::Index l = cfg_.distance_unit;
    const bool binarisation = cfg_.tau_rule == TauRule::kFullCost;
    double dist = 0.0;
    double bin = 0.0;
    for (Eigen::Index n = 0; n < k; ++n) {
      // eq. (4): E_g(tau) for tau = n + 1 (and the goal context's term)
      goal_terms_(n) = goal_energy(pred.col(n), goal_, goal_w_, contexts.col(n), goal_context_,
                                   use_context_ ? cfg_.goal_context_weight : 0.0);
      // eq. (4): E_c(tau) = 1/2 sum_{m=1}^{tau} (p-hat^l_m)^2  (or sum_m p-hat^l_m, linear)
      const double d = pred(l, n);
      dist += cfg_.distance == DistanceCost::kSquared ? 0.5 * d * d : d;
      distance_cum_(n) = dist;
      // eq. (4): E_m(tau) = sum_{m=0}^{tau-1} e_m(x_m), needed here only by the paper's tau rule
      if (binarisation) {
        bin += binarisation_energy(x(n), cfg_.temperature);
        binarisation_cum_(n) = bin;
      }
      // section 4.2: the cost minimised over tau (TauRule)
      criterion_(n) = cfg_.eps * goal_terms_(n) + cfg_.gamma * distance_cum_(n) +
                      (binarisation ? cfg_.mu * binarisation_cum_(n) : 0.0);
    }
  }

  // Section 4.2: the tau (1..count) of least criterion; the smallest on ties.
  int select_tau() const {
    int best = 0;
    for (int n = 1; n < count_; ++n)
      if (criterion_(n) < criterion_(best)) best = n;
    return best + 1;
  }

  // Best prefix of a binary program: the tau (1..count) of least eps E_g + gamma E_c.
  int select_prefix() const {
    int best = 0;
    double best_cost = cfg_.eps * goal_terms_(0) + cfg_.gamma * distance_cum_(0);
    for (int n = 1; n < count_; ++n) {
      const double j = cfg_.eps * goal_terms_(n) + cfg_.gamma * distance_cum_(n);
      if (j < best_cost) {
        best_cost = j;
        best = n;
      }
    }
    return best + 1;
  }

  // The terms of eq. (4) at tau (1..count) of the last forward(); E_m over x_0..x_{tau-1}.
  CostTerms terms(int tau, bool binary = false) const {
    CostTerms t;
    t.goal = goal_terms_(tau - 1);
    t.distance = distance_cum_(tau - 1);
    if (!binary) {
      // eq. (4): E_m = -sum_{n=0}^{tau-1} int_0^{x_n} [phi((x - 0.5)/T) - x] dx
      for (Eigen::Index n = 0; n < tau; ++n) t.binarisation += binarisation_energy(x_(n), cfg_.temperature);
    }
    t.total = cfg_.eps * t.goal + cfg_.gamma * t.distance + cfg_.mu * t.binarisation;
    return t;
  }

  // eq. (5) with the sign reversed: grad(n) = w_goal dE_g/dx_n + w_distance dE_c/dx_n +
  // w_binarisation dE_m/dx_n for n < tau (the first two back-propagated through the cascade to
  // the motor unit), 0 for n >= tau. With (eps, gamma, mu) it is dE/dx = -delta x_n.
  void gradient(int tau, double w_goal, double w_distance, double w_binarisation,
                Eigen::Ref<Eigen::VectorXd> grad) {
    const ConstPMap pred = kernel_->predicted();
    const Eigen::Index l = cfg_.distance_unit;
    seed_.leftCols(tau).setZero();
    // eq. (4): dE_g/dp-hat_tau = p-hat_tau - p_d (times the unit weights)
    if (w_goal != 0.0) seed_.col(tau - 1) = w_goal * goal_w_.cwiseProduct(pred.col(tau - 1) - goal_);
    // the goal context's term: dE_g/dc_tau = w_c (c_tau - c_d)
    if (use_context_)
      context_seed_ = w_goal * cfg_.goal_context_weight * (kernel_->contexts().col(tau - 1) - goal_context_);
    // eq. (4): dE_c/dp-hat^l_n = p-hat^l_n (squared) or 1 (linear), n = 1..tau
    if (w_distance != 0.0) {
      for (Eigen::Index n = 0; n < tau; ++n)
        seed_(l, n) += w_distance * (cfg_.distance == DistanceCost::kSquared ? pred(l, n) : 1.0);
    }
    // back-propagation through the cascade to every motor input (section 4.2, ref. [19])
    kernel_->backward(tau, seed_, context_seed_, grad_xin_);
    for (Eigen::Index n = 0; n < grad.size(); ++n) {
      if (n >= tau) {
        grad(n) = 0.0;
        continue;
      }
      // chain rule through the motor input transform (MotorInput), then eq. (5)'s third term
      grad(n) = grad_xin_(n) * dxin_(n) +
                w_binarisation * binarisation_gradient(x_(n), cfg_.temperature);
    }
  }

 private:
  std::unique_ptr<CascadeKernel> kernel_;
  CostConfig cfg_;
  Eigen::VectorXd goal_;
  Eigen::VectorXd goal_context_;      // C or empty: c_d
  bool use_context_ = false;          // a goal context with a positive weight
  Eigen::VectorXd context_seed_;      // C (or empty): explicit dE/dc_tau
  Eigen::VectorXd goal_w_;            // P: weight of each unit in E_g
  int count_ = 0;
  Eigen::VectorXd x_;                 // motor units of the last forward()
  Eigen::VectorXd xin_;               // their network inputs
  Eigen::VectorXd dxin_;              // d xin / d x
  Eigen::VectorXd goal_terms_;        // E_g(tau), entry tau - 1
  Eigen::VectorXd distance_cum_;      // E_c(tau)
  Eigen::VectorXd binarisation_cum_;  // E_m(tau) (TauRule::kFullCost only)
  Eigen::VectorXd criterion_;         // what tau minimises
  Eigen::MatrixXd seed_;              // P x steps: explicit dE/dp-hat_{n+1}
  Eigen::VectorXd grad_xin_;          // dE/dxin_n
};

}  // namespace situated::plan::detail
