// The offline replay of the test of section 5.1 (tools/situated/retrain_eval.hpp).
#include "retrain_eval.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "situated/core/random.hpp"
#include "situated/model_trainer/training.hpp"

namespace situated::tools::retrain {
namespace {

// A small deterministic environment: 6 places, each with its own sensory image, and the place
// a decision leads to (next[place][x]); the robot branches at random.
std::vector<Event> travel(std::size_t events, std::uint64_t seed) {
  const double image[6][5] = {{0.1, 0.1, 0.1, 0.3, 0.1}, {0.9, 0.1, 0.5, 0.5, 0.1}, {0.5, 0.9, 0.1, 0.2, 0.1},
                              {0.1, 0.5, 0.9, 0.7, 0.9}, {0.9, 0.9, 0.5, 0.4, 0.1}, {0.5, 0.1, 0.9, 0.6, 0.1}};
  const int next[6][2] = {{1, 2}, {3, 4}, {5, 0}, {2, 1}, {0, 5}, {4, 3}};
  Rng rng(seed);
  std::vector<Event> out;
  int place = 0;
  for (std::size_t i = 0; i < events; ++i) {
    const int x = rng.uniform() < 0.5 ? 0 : 1;
    out.push_back({Eigen::Map<const Eigen::VectorXd>(image[place], 5), x});
    place = next[place][x];
  }
  return out;
}

rnn::ForwardModel trained_on(const std::vector<Event>& seq, std::size_t n, std::uint64_t seed) {
  rnn::Dataset d;
  d.p.resize(5, static_cast<Eigen::Index>(n));
  d.x.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    d.p.col(static_cast<Eigen::Index>(i)) = seq[i].p;
    d.x(static_cast<Eigen::Index>(i)) = seq[i].x;
  }
  model_trainer::ProtocolConfig pc = model_trainer::default_protocol_config();
  pc.train.mode = rnn::TrainMode::kWarmupClosedLoop;
  pc.train.adam = true;
  pc.train.learning_rate = 0.01;
  pc.train.stride = 0;  // consecutive windows: a fraction of the cost of stride 2 (ASan)
  pc.train.iterations = 2000;
  pc.train.seed = seed;
  pc.max_runs = 1;
  return model_trainer::train_protocol(d, rnn::sizes_defaults(), pc).best.trained.model;
}

// The walk and the models most tests share, trained once (training dominates the test's time).
const std::vector<Event>& shared_walk() {
  static const std::vector<Event> seq = travel(500, 11);
  return seq;
}
const rnn::ForwardModel& shared_model(int which) {
  static const rnn::ForwardModel a = trained_on(shared_walk(), 200, 2);
  static const rnn::ForwardModel b = trained_on(shared_walk(), 200, 3);
  return which == 0 ? a : b;
}

TestConfig small_config() {
  TestConfig c = test_config_defaults();
  c.tests = 12;
  return c;
}

TEST(RetrainEval, TravelsFollowOneAnotherAlongTheSequence) {
  const std::vector<Event> seq = travel(400, 3);
  const rnn::ForwardModel m = rnn::ForwardModel::random(rnn::sizes_defaults(), 0.5, 7);
  const TestConfig c = small_config();
  const Evaluation ev = evaluate({m}, seq, 100, 100, c);
  ASSERT_FALSE(ev.travels.empty());
  EXPECT_EQ(ev.travels.front().start, 100u);
  for (std::size_t i = 0; i + 1 < ev.travels.size(); ++i) {
    const TestTravel& t = ev.travels[i];
    const std::size_t end = t.situated ? t.situated_at + static_cast<std::size_t>(c.lookahead) + 1
                                       : t.start + static_cast<std::size_t>(c.max_steps);
    EXPECT_EQ(ev.travels[i + 1].start, end) << "travel " << i;
    if (t.situated) {
      EXPECT_EQ(t.situated_at, t.start + static_cast<std::size_t>(t.steps) - 1);
    } else {
      EXPECT_EQ(t.steps, c.max_steps);
    }
  }
  EXPECT_LE(ev.travels.size(), static_cast<std::size_t>(c.tests));
  // With an end, no travel reads an event at or beyond it.
  TestConfig bounded = c;
  bounded.end = 160;
  const Evaluation in = evaluate({m}, seq, 100, 100, bounded);
  for (const TestTravel& t : in.travels) {
    const std::size_t last = t.situated ? t.situated_at + static_cast<std::size_t>(c.lookahead)
                                        : t.start + static_cast<std::size_t>(c.max_steps) - 1;
    EXPECT_LT(last, 160u);
  }
}

TEST(RetrainEval, OneModelIsJudgedByTheSituatorsOwnRuleAndLookahead) {
  const std::vector<Event>& seq = shared_walk();
  const rnn::ForwardModel& m = shared_model(0);
  TestConfig c = small_config();
  const Evaluation ev = evaluate({m}, seq, 200, 200, c);
  ASSERT_GT(ev.situated, 0);
  // Replay the first situated travel with a Situator of the same seed, restarted as often.
  std::size_t restarts = 0;
  for (const TestTravel& t : ev.travels) {
    ++restarts;
    if (!t.situated) continue;
    situator::Situator s(m, c.situator);  // evaluate() restarts it at every travel
    for (std::size_t r = 0; r < restarts; ++r) s.restart();
    situator::Observation o;
    for (std::size_t i = t.start; i <= t.situated_at; ++i) o = s.observe(seq[i].p, seq[i].x);
    EXPECT_TRUE(o.situated);
    EXPECT_EQ(o.steps, t.steps);
    std::vector<double> program;
    Eigen::MatrixXd actual(5, c.lookahead);
    for (int j = 0; j < c.lookahead; ++j) {
      program.push_back(seq[t.situated_at + static_cast<std::size_t>(j)].x);
      actual.col(j) = seq[t.situated_at + static_cast<std::size_t>(j) + 1].p;
    }
    const Eigen::MatrixXd predicted = s.lookahead(program).p;
    EXPECT_NEAR(t.mspe, (predicted - actual).squaredNorm() / static_cast<double>(actual.size()), 1e-12);
    ASSERT_EQ(t.step_mse.size(), static_cast<std::size_t>(c.lookahead));
    for (int j = 0; j < c.lookahead; ++j)
      EXPECT_NEAR(t.step_mse[static_cast<std::size_t>(j)], (predicted.col(j) - actual.col(j)).squaredNorm() / 5.0, 1e-12);
    ASSERT_EQ(t.unit_mse.size(), 5u);
    for (int u = 0; u < 5; ++u)
      EXPECT_NEAR(t.unit_mse[static_cast<std::size_t>(u)],
                  (predicted.row(u) - actual.row(u)).squaredNorm() / static_cast<double>(c.lookahead), 1e-12);
    break;
  }
}

TEST(RetrainEval, ATrainedModelBeatsTheBaselinesAndIsDeterministic) {
  const std::vector<Event>& seq = shared_walk();
  const rnn::ForwardModel& m = shared_model(0);
  const TestConfig c = small_config();
  const Evaluation a = evaluate({m}, seq, 200, 200, c);
  const Evaluation b = evaluate({m}, seq, 200, 200, c);
  ASSERT_GT(a.situated, c.tests / 2);
  EXPECT_LT(a.mspe, a.mspe_mean_baseline / 4.0);
  EXPECT_LT(a.one_step_after_situated, a.mspe_mean_baseline / 4.0);
  EXPECT_EQ(a.mspe, b.mspe);
  EXPECT_EQ(a.avg_steps, b.avg_steps);
  // The memoryless predictor of this environment is exact (the image names the place).
  EXPECT_LT(a.mspe_memoryless, 1e-12);
}

TEST(RetrainEval, AnEnsembleLooksAheadWithTheMeanOfItsMembers) {
  const std::vector<Event>& seq = shared_walk();
  const rnn::ForwardModel& a = shared_model(0);
  const rnn::ForwardModel& b = shared_model(1);
  const TestConfig c = small_config();
  const Evaluation ens = evaluate({a, b}, seq, 200, 200, c);
  ASSERT_GT(ens.situated, 0);
  const TestTravel& t = ens.travels.front();
  ASSERT_TRUE(t.situated) << "the first travel of this environment situates";
  // Each member follows the travel from its own random context (seeds seed and seed + stride).
  std::vector<double> program;
  Eigen::MatrixXd actual(5, c.lookahead);
  for (int j = 0; j < c.lookahead; ++j) {
    program.push_back(seq[t.situated_at + static_cast<std::size_t>(j)].x);
    actual.col(j) = seq[t.situated_at + static_cast<std::size_t>(j) + 1].p;
  }
  // The joint closed loop: each member's step from its own context, the mean fed back to all.
  std::vector<situator::Situator> members;
  std::uint64_t seed = c.situator.seed;
  for (const rnn::ForwardModel* m : {&a, &b}) {
    situator::SituatorConfig sc = c.situator;
    sc.seed = seed;
    seed += 1000003;
    members.emplace_back(*m, sc);
    members.back().restart();  // evaluate() restarts every member at the travel's start
    for (std::size_t i = t.start; i <= t.situated_at; ++i) members.back().observe(seq[i].p, seq[i].x);
  }
  Eigen::MatrixXd mean(5, c.lookahead);
  Eigen::VectorXd p = seq[t.situated_at].p;
  std::vector<Eigen::VectorXd> ctx{members[0].context(), members[1].context()};
  for (int j = 0; j < c.lookahead; ++j) {
    const rnn::StepOutput oa = rnn::step(a, p, program[static_cast<std::size_t>(j)], ctx[0]);
    const rnn::StepOutput ob = rnn::step(b, p, program[static_cast<std::size_t>(j)], ctx[1]);
    mean.col(j) = 0.5 * oa.p + 0.5 * ob.p;
    p = mean.col(j);
    ctx = {oa.c, ob.c};
  }
  EXPECT_NEAR(t.mspe, (mean - actual).squaredNorm() / static_cast<double>(actual.size()), 1e-12);
}

TEST(RetrainEval, SnappingRoundsOnlyTheFedBackInputs) {
  const std::vector<Event>& seq = shared_walk();
  const rnn::ForwardModel& m = shared_model(0);
  TestConfig c = small_config();
  const Evaluation plain = evaluate({m}, seq, 200, 200, c);
  c.snap_levels = {6, 6, 6, 0, 2};
  const Evaluation snapped = evaluate({m}, seq, 200, 200, c);
  // Situating is open loop: the same travels, the same steps.
  ASSERT_EQ(plain.travels.size(), snapped.travels.size());
  for (std::size_t i = 0; i < plain.travels.size(); ++i) EXPECT_EQ(plain.travels[i].steps, snapped.travels[i].steps);
  // Replay one lookahead with the rounding by hand.
  const TestTravel* t = nullptr;
  std::size_t restarts = 0;
  for (const TestTravel& x : snapped.travels) {
    ++restarts;
    if (x.situated) {
      t = &x;
      break;
    }
  }
  ASSERT_NE(t, nullptr);
  situator::Situator s(m, c.situator);
  for (std::size_t r = 0; r < restarts; ++r) s.restart();
  for (std::size_t i = t->start; i <= t->situated_at; ++i) s.observe(seq[i].p, seq[i].x);
  Eigen::VectorXd p = seq[t->situated_at].p, ctx = s.context();
  double sum = 0.0;
  for (int j = 0; j < c.lookahead; ++j) {
    const std::size_t n = t->situated_at + static_cast<std::size_t>(j);
    const rnn::StepOutput o = rnn::step(m, p, seq[n].x, ctx);
    sum += (o.p - seq[n + 1].p).squaredNorm();
    p = o.p;
    for (int u : {0, 1, 2}) p[u] = 0.1 + 0.16 * std::clamp(std::round((p[u] - 0.1) / 0.16), 0.0, 5.0);
    p[4] = p[4] < 0.5 ? 0.1 : 0.9;
    ctx = o.c;
  }
  EXPECT_NEAR(t->mspe, sum / (5.0 * c.lookahead), 1e-12);
}

TEST(RetrainEval, BadArgumentsAreRefused) {
  const std::vector<Event> seq = travel(100, 1);
  const rnn::ForwardModel m = rnn::ForwardModel::random(rnn::sizes_defaults(), 0.5, 7);
  const TestConfig c = small_config();
  EXPECT_THROW(evaluate({}, seq, 50, 50, c), std::invalid_argument);
  EXPECT_THROW(evaluate({m}, seq, 1, 50, c), std::invalid_argument);
  EXPECT_THROW(evaluate({m}, seq, 50, 100, c), std::invalid_argument);
  std::vector<Event> bad = seq;
  bad[70].p = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(evaluate({m}, bad, 50, 50, c), std::invalid_argument);
  TestConfig zero = c;
  zero.tests = 0;
  EXPECT_THROW(evaluate({m}, seq, 50, 50, zero), std::invalid_argument);
  // Too short a sequence for one travel: no travel, not an error.
  EXPECT_TRUE(evaluate({m}, seq, 50, 95, c).travels.empty());
  TestConfig beyond = c;
  beyond.end = 101;
  EXPECT_THROW(evaluate({m}, seq, 50, 50, beyond), std::invalid_argument);
}

}  // namespace
}  // namespace situated::tools::retrain
