#include "retrain_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "learn_eval.hpp"

namespace situated::tools::retrain {

namespace {

// Seeds of the ensemble members' situators: member m draws its contexts from seed + m * this
// (far apart, so members never share a stream).
constexpr std::uint64_t kMemberSeedStride = 1000003;

learn_eval::Vec to_vec(const Eigen::Ref<const Eigen::VectorXd>& v) { return {v.data(), v.data() + v.size()}; }

double mean_or_nan(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Mean square difference per unit of two P x k matrices.
double mse(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  return (a - b).squaredNorm() / static_cast<double>(a.size());
}

// Unit u rounded to the nearest of levels[u] values evenly spread over the sigmoid range.
Eigen::VectorXd snap(const Eigen::Ref<const Eigen::VectorXd>& p, const std::vector<int>& levels) {
  constexpr double kLo = 0.1, kHi = 0.9;  // the encoder's range of every unit (docs/LEARNING.md)
  Eigen::VectorXd out = p;
  for (std::size_t u = 0; u < levels.size() && static_cast<Eigen::Index>(u) < p.size(); ++u) {
    if (levels[u] < 2) continue;
    const double step = (kHi - kLo) / (levels[u] - 1);
    const double k = std::clamp(std::round((p[static_cast<Eigen::Index>(u)] - kLo) / step), 0.0, double(levels[u] - 1));
    out[static_cast<Eigen::Index>(u)] = kLo + k * step;
  }
  return out;
}

}  // namespace

TestConfig test_config_defaults() { return TestConfig{}; }

Evaluation evaluate(const std::vector<rnn::ForwardModel>& models, const std::vector<Event>& sequence,
                    std::size_t train_samples, std::size_t first, const TestConfig& cfg) {
  if (models.empty()) throw std::invalid_argument("retrain::evaluate: no model");
  const int P = models.front().sizes().p;
  for (const rnn::ForwardModel& m : models)
    if (m.sizes().p != P) throw std::invalid_argument("retrain::evaluate: the models differ in sensory units");
  for (std::size_t i = 0; i < sequence.size(); ++i)
    if (sequence[i].p.size() != P)
      throw std::invalid_argument("retrain::evaluate: event " + std::to_string(i) + " has " +
                                  std::to_string(sequence[i].p.size()) + " sensory units, the model " + std::to_string(P));
  if (train_samples < 2 || train_samples > sequence.size())
    throw std::invalid_argument("retrain::evaluate: train_samples must be 2..the sequence's length");
  const std::size_t end = cfg.end == 0 ? sequence.size() : cfg.end;
  if (end > sequence.size()) throw std::invalid_argument("retrain::evaluate: end is beyond the sequence");
  if (first >= end) throw std::invalid_argument("retrain::evaluate: first is at or beyond the end");
  if (cfg.tests < 1 || cfg.lookahead < 1 || cfg.max_steps < 2)
    throw std::invalid_argument("retrain::evaluate: tests, lookahead >= 1 and max_steps >= 2");
  situator::validate(cfg.situator);

  std::vector<learn_eval::Step> training;
  for (std::size_t i = 0; i < train_samples; ++i) training.push_back({to_vec(sequence[i].p), sequence[i].x});
  const learn_eval::Vec mean = learn_eval::mean_p(training);
  const Eigen::Map<const Eigen::VectorXd> mean_p(mean.data(), P);
  const learn_eval::Memoryless memoryless(training, cfg.key_units);

  std::vector<situator::Situator> members;
  for (std::size_t m = 0; m < models.size(); ++m) {
    situator::SituatorConfig sc = cfg.situator;
    sc.seed = cfg.situator.seed + m * kMemberSeedStride;
    members.emplace_back(models[m], sc);
  }
  const std::size_t k = static_cast<std::size_t>(cfg.lookahead);
  const double scale = 1.0 / static_cast<double>(models.size());

  Evaluation ev;
  std::size_t cursor = first;
  for (int test = 0; test < cfg.tests; ++test) {
    // A travel needs room for a few open-loop steps and the lookahead after them.
    if (cursor + k + 2 > end) break;
    for (situator::Situator& s : members) s.restart();
    TestTravel t;
    t.start = cursor;
    // Open loop (section 5.1): every member follows the actual inputs with its own context; the
    // ensemble's prediction is the members' mean, judged by the situator's rule.
    int streak = 0;
    std::size_t i = cursor;
    bool cut_short = false;
    for (int step = 1; step <= cfg.max_steps; ++step, ++i) {
      if (i + k >= end) {  // no room left for the lookahead after this step
        cut_short = true;
        break;
      }
      Eigen::VectorXd predicted = Eigen::VectorXd::Zero(P);
      bool has_prediction = true, own_rule = false;
      for (situator::Situator& s : members) {
        const situator::Observation o = s.observe(sequence[i].p, sequence[i].x);
        if (o.predicted) predicted += scale * *o.predicted;
        else has_prediction = false;
        own_rule = o.situated;
      }
      if (has_prediction) {
        const double worst = (sequence[i].p - predicted).cwiseAbs().maxCoeff();
        streak = worst < cfg.situator.threshold ? streak + 1 : 0;
      }
      // One member is judged by its own rule (the situator service's, which may follow several
      // contexts); an ensemble by its mean prediction.
      if (members.size() == 1 ? own_rule : streak >= cfg.situator.successes) {
        t.situated = true;
        t.steps = step;
        t.situated_at = i;
        break;
      }
    }
    if (cut_short) break;
    std::vector<learn_eval::Step> travel;
    const std::size_t travel_end = t.situated ? t.situated_at + k + 1 : cursor + static_cast<std::size_t>(cfg.max_steps);
    for (std::size_t j = cursor; j < travel_end; ++j) travel.push_back({to_vec(sequence[j].p), sequence[j].x});
    t.memoryless_steps = learn_eval::steps_to_situate(learn_eval::memoryless_errors(memoryless, travel),
                                                      cfg.situator.threshold, cfg.situator.successes);
    if (!t.situated) {
      t.steps = cfg.max_steps;
      cursor += static_cast<std::size_t>(cfg.max_steps);
      ev.travels.push_back(t);
      continue;
    }
    // Closed loop (eq. 2 with p_n = p-hat_n) from the situated state under the decisions the
    // robot took next, against the inputs it met.
    const std::size_t n = t.situated_at;
    std::vector<double> program;
    std::vector<int> program_i;
    Eigen::MatrixXd actual(P, static_cast<Eigen::Index>(k));
    for (std::size_t j = 0; j < k; ++j) {
      program.push_back(sequence[n + j].x);
      program_i.push_back(sequence[n + j].x);
      actual.col(static_cast<Eigen::Index>(j)) = sequence[n + j + 1].p;
    }
    // eq. (2) in closed loop from each member's situated state; the mean prediction (rounded,
    // with snap_levels) is every member's next input.
    Eigen::MatrixXd predicted(P, static_cast<Eigen::Index>(k));
    {
      Eigen::VectorXd p_in = sequence[n].p;
      std::vector<Eigen::VectorXd> contexts;
      for (const situator::Situator& s : members) contexts.push_back(s.context());
      for (std::size_t j = 0; j < k; ++j) {
        Eigen::VectorXd mean_next = Eigen::VectorXd::Zero(P);
        for (std::size_t m = 0; m < members.size(); ++m) {
          rnn::StepOutput out = rnn::step(models[m], p_in, program[j], contexts[m]);
          mean_next += scale * out.p;
          contexts[m] = std::move(out.c);
        }
        predicted.col(static_cast<Eigen::Index>(j)) = mean_next;
        p_in = snap(mean_next, cfg.snap_levels);
      }
    }
    // The open-loop one-step predictions over the same steps (the members keep following).
    std::vector<situator::Situator> followers = members;
    Eigen::MatrixXd one_step(P, static_cast<Eigen::Index>(k));
    one_step.setZero();
    for (std::size_t j = 0; j < k; ++j) {
      Eigen::VectorXd step_pred = Eigen::VectorXd::Zero(P);
      for (situator::Situator& s : followers) {
        const situator::Observation o = s.observe(sequence[n + j + 1].p, sequence[n + j + 1].x);
        step_pred += scale * *o.predicted;
      }
      one_step.col(static_cast<Eigen::Index>(j)) = step_pred;
    }
    const std::vector<learn_eval::Vec> ml = memoryless.lookahead(to_vec(sequence[n].p), program_i);
    Eigen::MatrixXd ml_pred(P, static_cast<Eigen::Index>(k));
    for (std::size_t j = 0; j < k; ++j)
      ml_pred.col(static_cast<Eigen::Index>(j)) = Eigen::Map<const Eigen::VectorXd>(ml[j].data(), P);
    t.mspe = mse(predicted, actual);
    for (Eigen::Index u = 0; u < P; ++u) t.unit_mse.push_back(mse(predicted.row(u), actual.row(u)));
    for (std::size_t j = 0; j < k; ++j)
      t.step_mse.push_back(mse(predicted.col(static_cast<Eigen::Index>(j)), actual.col(static_cast<Eigen::Index>(j))));
    t.mspe_mean_baseline = mse(mean_p.replicate(1, static_cast<Eigen::Index>(k)), actual);
    t.mspe_memoryless = mse(ml_pred, actual);
    t.one_step_after_situated = mse(one_step, actual);
    ev.travels.push_back(t);
    cursor = n + k + 1;
  }

  std::vector<double> mspe, steps, base_mean, base_ml, one, ml_steps;
  for (const TestTravel& t : ev.travels) {
    steps.push_back(t.steps);
    if (t.memoryless_steps > 0) ml_steps.push_back(t.memoryless_steps);
    if (!t.situated) continue;
    ++ev.situated;
    mspe.push_back(t.mspe);
    base_mean.push_back(t.mspe_mean_baseline);
    base_ml.push_back(t.mspe_memoryless);
    one.push_back(t.one_step_after_situated);
  }
  ev.mspe = mean_or_nan(mspe);
  ev.avg_steps = mean_or_nan(steps);
  ev.mspe_mean_baseline = mean_or_nan(base_mean);
  ev.mspe_memoryless = mean_or_nan(base_ml);
  ev.one_step_after_situated = mean_or_nan(one);
  ev.avg_memoryless_steps = mean_or_nan(ml_steps);
  return ev;
}

}  // namespace situated::tools::retrain
