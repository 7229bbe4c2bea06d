// The forward model of Tani (1996), Fig. 5 and eq. (2): a three-layer net of logistic units with
// biases. Input layer [p_n; x_n; c_n] (sensory, motor, context), one hidden layer, output layer
// [p_{n+1}; c_{n+1}]. The model is constant (weights only); the context c_n is the caller's state.
#pragma once

#include "situated/core/random.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace situated::rnn {

// Unit counts of the three layers.
struct Sizes {
  int p = 0;       // sensory units P: p_n in the input layer, p_{n+1} in the output layer
  int c = 0;       // context units C: c_n in the input layer, c_{n+1} in the output layer
  int hidden = 0;  // hidden units H
  bool operator==(const Sizes&) const = default;
};

// The paper's net (section 5.1): 10 input units (P = 5, the motor unit x, C = 4), 12 hidden,
// 9 output (P + C).
Sizes sizes_defaults();

// Throws std::invalid_argument unless p, c and hidden are all positive.
void validate(const Sizes& sizes);

// Where each weight sits in the one flat parameter vector theta (so an optimiser and a checkpoint
// see one vector):
//   theta = [vec(W1); b1; vec(W2); b2],   vec() column-major,
// so [W1 b1] is one H x (P+1+C+1) column-major block and [W2 b2] one (P+C) x (H+1) block.
// W1 columns: p_n (0..P-1), x_n (P), c_n (P+1..P+C). W2 rows: p_{n+1} (0..P-1), c_{n+1} (P..P+C-1).
struct ParamLayout {
  Eigen::Index w1 = 0;    // offset of W1, H x (P+1+C)
  Eigen::Index b1 = 0;    // offset of b1, H
  Eigen::Index w2 = 0;    // offset of W2, (P+C) x H
  Eigen::Index b2 = 0;    // offset of b2, P+C
  Eigen::Index size = 0;  // total parameter count
};
ParamLayout param_layout(const Sizes& sizes);
inline Eigen::Index input_units(const Sizes& s) { return s.p + 1 + s.c; }
inline Eigen::Index output_units(const Sizes& s) { return s.p + s.c; }

// Mutable views of a flat parameter vector (valid while the vector is neither resized nor moved).
struct ParamViews {
  Eigen::Map<Eigen::MatrixXd> w1;
  Eigen::Map<Eigen::VectorXd> b1;
  Eigen::Map<Eigen::MatrixXd> w2;
  Eigen::Map<Eigen::VectorXd> b2;
};
// Throws std::invalid_argument when theta.size() != param_layout(sizes).size.
ParamViews param_views(Eigen::VectorXd& theta, const Sizes& sizes);

// The constant model: sizes and weights. Cheap to copy (one vector).
class ForwardModel {
 public:
  // Throws std::invalid_argument for bad sizes or params.size() != param_layout(sizes).size.
  ForwardModel(const Sizes& sizes, Eigen::VectorXd params);
  // Every weight and bias uniform in [-init_scale, init_scale], drawn in theta order.
  static ForwardModel random(const Sizes& sizes, double init_scale, Rng& rng);
  static ForwardModel random(const Sizes& sizes, double init_scale, std::uint64_t seed);

  const Sizes& sizes() const { return sizes_; }
  const Eigen::VectorXd& params() const { return params_; }
  Eigen::Map<const Eigen::MatrixXd> w1() const;  // H x (P+1+C)
  Eigen::Map<const Eigen::VectorXd> b1() const;  // H
  Eigen::Map<const Eigen::MatrixXd> w2() const;  // (P+C) x H
  Eigen::Map<const Eigen::VectorXd> b2() const;  // P+C

 private:
  Sizes sizes_;
  ParamLayout layout_;
  Eigen::VectorXd params_;
};

// One step's output.
struct StepOutput {
  Eigen::VectorXd p;  // P: prediction p-hat_{n+1}
  Eigen::VectorXd c;  // C: context c_{n+1}
};

// One step of eq. (2) from p_n (P), x_n, c_n (C). Throws std::invalid_argument on wrong sizes.
StepOutput step(const ForwardModel& model, const Eigen::Ref<const Eigen::VectorXd>& p, double x,
                const Eigen::Ref<const Eigen::VectorXd>& c);

// Batched: column b of p (P x B), x (B) and c (C x B) is one independent step; p_next (P x B) and
// c_next (C x B) receive the outputs (they may not alias the inputs).
void step_batch(const ForwardModel& model, const Eigen::Ref<const Eigen::MatrixXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> p_next,
                Eigen::Ref<Eigen::MatrixXd> c_next);

// A rollout of k steps.
struct Rollout {
  Eigen::MatrixXd p;  // P x k: column n is the prediction p-hat_{n+1}
  Eigen::MatrixXd c;  // C x k: column n is the context c_{n+1}
};

// Closed-loop lookahead (the dotted loop of Fig. 5): from p_0 and c_0 and the motor program
// x_0..x_{k-1}, each prediction fed back as the next sensory input. Returns p-hat_1..p-hat_k
// and c_1..c_k.
Rollout lookahead(const ForwardModel& model, const Eigen::Ref<const Eigen::VectorXd>& p0,
                  const Eigen::Ref<const Eigen::VectorXd>& c0,
                  const Eigen::Ref<const Eigen::VectorXd>& program);

// Open loop (situating): the input of step n is the actual p_n (column n of p, P x N) and x_n,
// the context carried over from c_0. Returns p-hat_{n+1} and c_{n+1} for n = 0..N-1.
Rollout open_loop(const ForwardModel& model, const Eigen::Ref<const Eigen::MatrixXd>& p,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& c0);

// B rollouts at once, as matrix columns.
struct BatchRollout {
  Eigen::MatrixXd p;  // P x (k B): column n B + b is p-hat_{n+1} of rollout b
  Eigen::MatrixXd c;  // C x (k B): column n B + b is c_{n+1} of rollout b
  Eigen::Index batch = 0;  // B
};

// Closed-loop lookahead of B motor programs (column b of programs, k x B) from p0 (P x B) and
// c0 (C x B).
BatchRollout lookahead_batch(const ForwardModel& model,
                             const Eigen::Ref<const Eigen::MatrixXd>& p0,
                             const Eigen::Ref<const Eigen::MatrixXd>& c0,
                             const Eigen::Ref<const Eigen::MatrixXd>& programs);

}  // namespace situated::rnn
