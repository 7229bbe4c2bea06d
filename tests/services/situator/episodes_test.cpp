#include "situated/situator/episodes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sit = situated::situator;
namespace rnn = situated::rnn;

namespace {
rnn::ForwardModel model() { return rnn::ForwardModel::random(rnn::sizes_defaults(), 1.0, 11); }

// Input seq: a fixed pseudo-random p and decision, the same for every caller.
sit::Input input(uint32_t seq) {
  sit::Input in;
  in.seq = seq;
  in.p.resize(5);
  for (int u = 0; u < 5; ++u) in.p[u] = 0.1 + 0.8 * ((seq * 7 + static_cast<uint32_t>(u) * 3) % 11) / 10.0;
  in.decision = static_cast<uint8_t>(seq % 3 == 1);
  in.awaiting_plan = seq % 2 == 0;
  return in;
}

sit::Episodes with_model(size_t history = 100) {
  sit::EpisodesConfig cfg = sit::default_episodes_config();
  cfg.history = history;
  sit::Episodes e(sit::default_situator_config(), cfg);
  e.set_model(model(), 3);
  return e;
}

void expect_same(const sit::Step& a, const sit::Step& b) {
  EXPECT_EQ(a.input.seq, b.input.seq);
  EXPECT_EQ(a.episode, b.episode);
  EXPECT_EQ(a.observation.situated, b.observation.situated);
  EXPECT_EQ(a.observation.steps, b.observation.steps);
  EXPECT_EQ(a.observation.context, b.observation.context) << "seq " << a.input.seq;
  ASSERT_EQ(a.observation.predicted.has_value(), b.observation.predicted.has_value());
  if (a.observation.predicted) {
    EXPECT_EQ(*a.observation.predicted, *b.observation.predicted);
  }
}
}  // namespace

TEST(Episodes, AResetAtAPassedInputSituatesTheSameTravelAsOneSentBeforeIt) {
  // Ahead of the robot: the episode starts when input 5 arrives.
  sit::Episodes ahead = with_model();
  for (uint32_t s = 0; s < 5; ++s) ASSERT_TRUE(ahead.input(input(s)));
  const sit::ResetResult r = ahead.reset(7, 5);
  EXPECT_TRUE(r.pending);
  EXPECT_TRUE(r.replayed.empty());
  std::vector<sit::Step> live;
  for (uint32_t s = 5; s < 20; ++s) live.push_back(*ahead.input(input(s)));
  EXPECT_EQ(live.front().episode, 7u);

  // Behind the robot: inputs 5..19 replayed from those kept, then the next one live.
  sit::Episodes behind = with_model();
  for (uint32_t s = 0; s < 20; ++s) EXPECT_EQ(behind.input(input(s))->episode, 0u);
  const sit::ResetResult b = behind.reset(7, 5);
  EXPECT_FALSE(b.pending);
  EXPECT_FALSE(b.truncated);
  ASSERT_EQ(b.replayed.size(), live.size());
  for (size_t i = 0; i < live.size(); ++i) {
    expect_same(b.replayed[i], live[i]);
    EXPECT_TRUE(b.replayed[i].replayed);
    EXPECT_FALSE(b.replayed[i].input.awaiting_plan) << "the planner answered it when the robot was there";
    EXPECT_FALSE(live[i].replayed);
  }
  expect_same(*behind.input(input(20)), *ahead.input(input(20)));
  EXPECT_EQ(behind.episode(), 7u);
}

TEST(Episodes, ResetAtZeroStartsAtTheNextInput) {
  sit::Episodes e = with_model();
  for (uint32_t s = 0; s < 6; ++s) e.input(input(s));
  ASSERT_TRUE(e.situator()->has_state());
  const sit::ResetResult r = e.reset(2, 0);
  EXPECT_FALSE(r.pending);
  EXPECT_TRUE(r.replayed.empty());
  EXPECT_FALSE(e.situator()->has_state()) << "restarted";
  const sit::Step st = *e.input(input(6));
  EXPECT_EQ(st.episode, 2u);
  EXPECT_EQ(st.observation.steps, 1);
  EXPECT_FALSE(st.observation.predicted.has_value());
  EXPECT_EQ(st.model_version, 3u);
}

TEST(Episodes, AResetOlderThanTheHistoryStartsAtTheOldestKeptInput) {
  sit::Episodes e = with_model(4);
  for (uint32_t s = 0; s < 10; ++s) e.input(input(s));
  EXPECT_EQ(e.kept(), 4u);
  const sit::ResetResult r = e.reset(1, 2);
  EXPECT_TRUE(r.truncated);
  ASSERT_EQ(r.replayed.size(), 4u);
  EXPECT_EQ(r.replayed.front().input.seq, 6u);
}

TEST(Episodes, InputsBeforeTheFirstModelAreKeptForAReplay) {
  sit::Episodes e(sit::default_situator_config(), sit::default_episodes_config());
  for (uint32_t s = 0; s < 8; ++s) EXPECT_FALSE(e.input(input(s)).has_value()) << "no model yet";
  e.set_model(model(), 1);
  const sit::ResetResult r = e.reset(4, 3);
  ASSERT_EQ(r.replayed.size(), 5u);
  EXPECT_EQ(r.replayed.front().input.seq, 3u);
  EXPECT_EQ(r.replayed.back().episode, 4u);
  EXPECT_EQ(r.replayed.back().model_version, 1u);
}

TEST(Episodes, BadInputsAreRefusedAndNotKept) {
  sit::Episodes e = with_model();
  sit::Input bad = input(0);
  bad.p.resize(4);
  EXPECT_THROW(e.input(bad), std::invalid_argument);
  bad = input(0);
  bad.p[1] = std::nan("");
  EXPECT_THROW(e.input(bad), std::invalid_argument);
  bad = input(0);
  bad.decision = 2;
  EXPECT_THROW(e.input(bad), std::invalid_argument);
  EXPECT_EQ(e.kept(), 0u);
  EXPECT_THROW(e.reset(0, 0), std::invalid_argument);
  sit::EpisodesConfig cfg;
  cfg.history = 0;
  EXPECT_THROW(sit::Episodes(sit::default_situator_config(), cfg), std::invalid_argument);
}

TEST(Episodes, LookaheadFromAGivenStateOrTheCurrentOne) {
  sit::Episodes e = with_model();
  sit::LookaheadQuery q;
  q.program = {1, 0, 1};
  EXPECT_THROW(sit::Episodes(sit::default_situator_config(), sit::default_episodes_config()).lookahead(q),
               std::invalid_argument)
      << "no model yet";
  for (uint32_t s = 0; s < 4; ++s) e.input(input(s));
  // The current state: the situator's own lookahead.
  const rnn::Rollout now = e.lookahead(q);
  const rnn::Rollout own = e.situator()->lookahead({1.0, 0.0, 1.0});
  ASSERT_EQ(now.p.cols(), 3);
  EXPECT_EQ(now.p, own.p);
  EXPECT_EQ(now.c, own.c);
  // A given state: eq. (2) in closed loop from it.
  q.context = {0.2f, 0.4f, 0.6f, 0.8f};
  q.p0 = {0.1f, 0.9f, 0.5f, 0.3f, 0.1f};
  Eigen::VectorXd c0(4), p0(5), x(3);
  c0 << 0.2f, 0.4f, 0.6f, 0.8f;
  p0 << 0.1f, 0.9f, 0.5f, 0.3f, 0.1f;
  x << 1, 0, 1;
  const rnn::Rollout given = e.lookahead(q);
  const rnn::Rollout direct = rnn::lookahead(e.situator()->model(), p0, c0, x);
  EXPECT_EQ(given.p, direct.p);
  EXPECT_EQ(given.c, direct.c);
}

TEST(Episodes, BadLookaheadQueriesNameTheField) {
  sit::Episodes e = with_model();
  e.input(input(0));
  auto message = [&](const sit::LookaheadQuery& q) {
    try {
      e.lookahead(q);
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string("no error");
  };
  sit::LookaheadQuery q;
  EXPECT_NE(message(q).find("program: 0 steps"), std::string::npos);
  q.program.assign(sit::kMaxLookahead + 1, 0);
  EXPECT_NE(message(q).find("program:"), std::string::npos);
  q.program = {0, 2};
  EXPECT_NE(message(q).find("program[1]"), std::string::npos);
  q.program = {0, 1};
  q.context = {0.5f};
  q.p0 = {0.1f, 0.1f, 0.1f, 0.1f, 0.1f};
  EXPECT_NE(message(q).find("context: 1 units"), std::string::npos);
  q.context = {0.5f, 0.5f, 0.5f, 0.5f};
  q.p0[2] = std::nanf("");
  EXPECT_NE(message(q).find("p0: NaN"), std::string::npos);
}
