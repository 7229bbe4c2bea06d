#include "situated/rnn/model.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace situated::rnn {

Sizes sizes_defaults() {
  Sizes s;
  s.p = 5;
  s.c = 4;
  s.hidden = 12;
  return s;
}

void validate(const Sizes& sizes) {
  if (sizes.p <= 0 || sizes.c <= 0 || sizes.hidden <= 0)
    throw std::invalid_argument("rnn::Sizes: p, c and hidden must be positive (got " +
                                std::to_string(sizes.p) + ", " + std::to_string(sizes.c) + ", " +
                                std::to_string(sizes.hidden) + ")");
}

ParamLayout param_layout(const Sizes& s) {
  ParamLayout l;
  l.w1 = 0;
  l.b1 = l.w1 + Eigen::Index{s.hidden} * input_units(s);
  l.w2 = l.b1 + s.hidden;
  l.b2 = l.w2 + output_units(s) * s.hidden;
  l.size = l.b2 + output_units(s);
  return l;
}

ParamViews param_views(Eigen::VectorXd& theta, const Sizes& s) {
  validate(s);
  const ParamLayout l = param_layout(s);
  if (theta.size() != l.size) throw std::invalid_argument("rnn::param_views: wrong parameter count");
  return ParamViews{Eigen::Map<Eigen::MatrixXd>(theta.data() + l.w1, s.hidden, input_units(s)),
                    Eigen::Map<Eigen::VectorXd>(theta.data() + l.b1, s.hidden),
                    Eigen::Map<Eigen::MatrixXd>(theta.data() + l.w2, output_units(s), s.hidden),
                    Eigen::Map<Eigen::VectorXd>(theta.data() + l.b2, output_units(s))};
}

ForwardModel::ForwardModel(const Sizes& sizes, Eigen::VectorXd params)
    : sizes_(sizes), params_(std::move(params)) {
  validate(sizes_);
  layout_ = param_layout(sizes_);
  if (params_.size() != layout_.size)
    throw std::invalid_argument("rnn::ForwardModel: " + std::to_string(params_.size()) +
                                " parameters, the sizes need " + std::to_string(layout_.size));
}

ForwardModel ForwardModel::random(const Sizes& sizes, double init_scale, Rng& rng) {
  validate(sizes);
  Eigen::VectorXd theta(param_layout(sizes).size);
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = rng.uniform(-init_scale, init_scale);
  return ForwardModel(sizes, std::move(theta));
}

ForwardModel ForwardModel::random(const Sizes& sizes, double init_scale, std::uint64_t seed) {
  Rng rng(seed);
  return random(sizes, init_scale, rng);
}

Eigen::Map<const Eigen::MatrixXd> ForwardModel::w1() const {
  return Eigen::Map<const Eigen::MatrixXd>(params_.data() + layout_.w1, sizes_.hidden,
                                           input_units(sizes_));
}
Eigen::Map<const Eigen::VectorXd> ForwardModel::b1() const {
  return Eigen::Map<const Eigen::VectorXd>(params_.data() + layout_.b1, sizes_.hidden);
}
Eigen::Map<const Eigen::MatrixXd> ForwardModel::w2() const {
  return Eigen::Map<const Eigen::MatrixXd>(params_.data() + layout_.w2, output_units(sizes_),
                                           sizes_.hidden);
}
Eigen::Map<const Eigen::VectorXd> ForwardModel::b2() const {
  return Eigen::Map<const Eigen::VectorXd>(params_.data() + layout_.b2, output_units(sizes_));
}

void step_batch(const ForwardModel& model, const Eigen::Ref<const Eigen::MatrixXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> p_next,
                Eigen::Ref<Eigen::MatrixXd> c_next) {
  const Sizes& s = model.sizes();
  const Eigen::Index nb = p.cols();
  if (p.rows() != s.p || c.rows() != s.c || x.size() != nb || c.cols() != nb ||
      p_next.rows() != s.p || p_next.cols() != nb || c_next.rows() != s.c || c_next.cols() != nb)
    throw std::invalid_argument("rnn::step_batch: inconsistent shapes");
  const Eigen::Map<const Eigen::MatrixXd> w1 = model.w1();
  const Eigen::Map<const Eigen::MatrixXd> w2 = model.w2();
  // eq. (2), hidden layer: h_n = sigma(W1 [p_n; x_n; c_n] + b1), by column blocks of W1
  Eigen::MatrixXd hidden = w1.leftCols(s.p) * p + w1.col(s.p) * x.transpose() +
                           w1.rightCols(s.c) * c;
  hidden.colwise() += model.b1();
  hidden = hidden.array().logistic().matrix();
  // eq. (2), output layer: [p_{n+1}; c_{n+1}] = sigma(W2 h_n + b2)
  Eigen::MatrixXd out = w2 * hidden;
  out.colwise() += model.b2();
  out = out.array().logistic().matrix();
  p_next = out.topRows(s.p);
  c_next = out.bottomRows(s.c);
}

StepOutput step(const ForwardModel& model, const Eigen::Ref<const Eigen::VectorXd>& p, double x,
                const Eigen::Ref<const Eigen::VectorXd>& c) {
  StepOutput o{Eigen::VectorXd(model.sizes().p), Eigen::VectorXd(model.sizes().c)};
  const Eigen::VectorXd xs = Eigen::VectorXd::Constant(1, x);
  step_batch(model, p, xs, c, o.p, o.c);
  return o;
}

BatchRollout lookahead_batch(const ForwardModel& model,
                             const Eigen::Ref<const Eigen::MatrixXd>& p0,
                             const Eigen::Ref<const Eigen::MatrixXd>& c0,
                             const Eigen::Ref<const Eigen::MatrixXd>& programs) {
  const Sizes& s = model.sizes();
  const Eigen::Index nb = programs.cols();
  const Eigen::Index k = programs.rows();
  if (p0.rows() != s.p || c0.rows() != s.c || p0.cols() != nb || c0.cols() != nb)
    throw std::invalid_argument("rnn::lookahead_batch: inconsistent shapes");
  BatchRollout r{Eigen::MatrixXd(s.p, k * nb), Eigen::MatrixXd(s.c, k * nb), nb};
  for (Eigen::Index n = 0; n < k; ++n) {
    // closed loop (Fig. 5, dotted): step n's input is p-hat_n (p_0 at n = 0)
    const Eigen::Index j = n * nb;
    if (n == 0) {
      step_batch(model, p0, programs.row(0).transpose(), c0, r.p.middleCols(0, nb),
                 r.c.middleCols(0, nb));
    } else {
      step_batch(model, r.p.middleCols(j - nb, nb), programs.row(n).transpose(),
                 r.c.middleCols(j - nb, nb), r.p.middleCols(j, nb), r.c.middleCols(j, nb));
    }
  }
  return r;
}

Rollout lookahead(const ForwardModel& model, const Eigen::Ref<const Eigen::VectorXd>& p0,
                  const Eigen::Ref<const Eigen::VectorXd>& c0,
                  const Eigen::Ref<const Eigen::VectorXd>& program) {
  BatchRollout b = lookahead_batch(model, p0, c0, program);
  return Rollout{std::move(b.p), std::move(b.c)};
}

Rollout open_loop(const ForwardModel& model, const Eigen::Ref<const Eigen::MatrixXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& c0) {
  const Sizes& s = model.sizes();
  const Eigen::Index n = p.cols();
  if (p.rows() != s.p || x.size() != n || c0.size() != s.c)
    throw std::invalid_argument("rnn::open_loop: inconsistent shapes");
  Rollout r{Eigen::MatrixXd(s.p, n), Eigen::MatrixXd(s.c, n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    // open loop: step i's input is the actual p_i, the context carried over from step i-1
    if (i == 0) {
      step_batch(model, p.col(0), x.segment(0, 1), c0, r.p.col(0), r.c.col(0));
    } else {
      step_batch(model, p.col(i), x.segment(i, 1), r.c.col(i - 1), r.p.col(i), r.c.col(i));
    }
  }
  return r;
}

}  // namespace situated::rnn
