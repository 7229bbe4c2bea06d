#include "situated/situator/node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/model.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/subscription.hpp"
#include "situated/situator/episodes.hpp"

namespace situated::situator {

using namespace std::chrono_literals;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  p.add("threshold", &c.situator.threshold, "per-unit |p - p-hat| below which a prediction is good (paper: 0.15)");
  p.add("successes", &c.situator.successes, "good predictions in succession to be situated (paper: 2)");
  p.add("hypotheses", &c.situator.hypotheses,
        "contexts followed at once while not situated: the carried one and fresh random draws; the first to predict "
        "`successes` times in a row is the situation (1: the paper's single context)");
  p.add("context_lo", &c.situator.context_lo, "the random initial context is uniform in [lo, hi]");
  p.add("context_hi", &c.situator.context_hi, "upper end of the random initial context");
  p.add("seed", &c.situator.seed, "seeds the initial contexts");
  p.add("history", &c.episodes.history, "sensory inputs kept for a RESET at an input already passed (events)");
}

int run(service::Context& ctx, const NodeConfig& cfg) {
  namespace t = msgs::topics;
  const bool ls = ctx.lockstep;
  // A replay publishes up to `history` situations at once, inside a DDS callback (where waiting
  // for acknowledgements would block the thread that receives them): the writer's keep-last
  // history holds a whole replay, so none is dropped before the readers have it.
  dds::QosProfile out_qos = t::qos(t::kSituation, ls);
  out_qos.depth = std::max<int32_t>(out_qos.depth, static_cast<int32_t>(std::min<size_t>(cfg.episodes.history, 1u << 20)) + 256);
  dds::Writer<msgs::Situation> out(ctx.participant, ctx.topic(t::kSituation), out_qos);
  std::mutex mu;
  Episodes episodes(cfg.situator, cfg.episodes);
  uint64_t refused = 0;  // lookahead requests answered with an error
  dds::Writer<msgs::LookaheadReply> replies(ctx.participant, ctx.topic(t::kLookaheadReply),
                                            t::qos(t::kLookaheadReply, ls));
  auto publish = [&](const Step& st) {
    const Observation& o = st.observation;
    msgs::Situation s{};
    s.header.stamp.sec = st.input.stamp_sec;
    s.header.stamp.nanosec = st.input.stamp_nanosec;
    s.header.frame_id = const_cast<char*>(st.input.frame.c_str());
    s.seq = st.input.seq;
    s.situated = o.situated;
    s.steps = static_cast<uint32_t>(o.steps);
    s.model_version = st.model_version;
    s.episode = st.episode;
    s.decision = st.input.decision;
    s.awaiting_plan = st.input.awaiting_plan;
    s.replayed = st.replayed;
    std::vector<float> c(o.context.data(), o.context.data() + o.context.size());
    std::vector<float> pv(st.input.p.data(), st.input.p.data() + st.input.p.size());
    std::vector<float> pred, err;
    if (o.predicted) {
      pred.assign(o.predicted->data(), o.predicted->data() + o.predicted->size());
      err.assign(o.error.data(), o.error.data() + o.error.size());
    }
    msgs::borrow(s.context, c);
    msgs::borrow(s.p, pv);
    msgs::borrow(s.predicted, pred);
    msgs::borrow(s.error, err);
    out.write(s);
  };

  service::Subscription<msgs::Model> models(ctx, t::kModel, "a model", mu, [&](const msgs::Model& m) {
    episodes.set_model(msgs::forward_model(m), m.version);
    const rnn::Sizes& s = episodes.situator()->model().sizes();
    ctx.log->info("model v{} ({}-{}-{}): situating from a random context", m.version, s.p + 1 + s.c, s.hidden,
                  s.p + s.c);
  });
  service::Subscription<msgs::SensoryInput> inputs(ctx, t::kSensoryInput, "sensory input", mu, [&](const msgs::SensoryInput& m) {
    Input in;
    in.seq = m.seq;
    const auto p = msgs::as_span(m.p);
    in.p.resize(static_cast<Eigen::Index>(p.size()));
    for (size_t i = 0; i < p.size(); ++i) in.p[static_cast<Eigen::Index>(i)] = p[i];
    in.decision = m.decision;
    in.awaiting_plan = m.awaiting_plan;
    in.stamp_sec = m.header.stamp.sec;
    in.stamp_nanosec = m.header.stamp.nanosec;
    in.frame = m.header.frame_id != nullptr ? m.header.frame_id : "";
    const bool was = episodes.situator() != nullptr && episodes.situator()->situated();
    std::optional<Step> st;
    try {
      st = episodes.input(in);
    } catch (const std::exception& e) {
      throw service::Dropped(fmt::format("{}: {}", m.seq, e.what()));
    }
    if (!st) return;  // nothing to predict with yet
    if (st->observation.situated != was)
      ctx.log->info("event {}: {} after {} steps", m.seq, st->observation.situated ? "situated" : "lost the situation",
                    st->observation.steps);
    publish(*st);
  });
  service::Subscription<msgs::SituatorCommand> commands(ctx, t::kSituatorCommand, "situator command", mu, [&](const msgs::SituatorCommand& m) {
    if (m.action != msgs::situator_command::kReset || m.id == 0)
      throw service::Dropped(fmt::format("{}: unknown action {} or id 0", m.id, m.action));
    const ResetResult r = episodes.reset(m.id, m.from_seq);
    if (r.truncated)
      ctx.log->warn("episode {}: input {} is no longer kept (history {}), starting at the oldest kept", m.id,
                    m.from_seq, cfg.episodes.history);
    for (const Step& st : r.replayed) publish(st);
    ctx.log->debug("episode {}: situating again from a random context {}", m.id,
                   r.pending ? fmt::format("at input {}", m.from_seq)
                             : m.from_seq == 0 ? std::string("at the next input")
                                               : fmt::format("from input {} ({} replayed)", m.from_seq,
                                                             r.replayed.size()));
  });
  // A request the model cannot answer is refused with a reply that says why.
  service::Subscription<msgs::LookaheadRequest> lookahead_in(ctx, t::kLookaheadRequest, "a lookahead request", mu, [&](const msgs::LookaheadRequest& m) {
    msgs::LookaheadReply r{};
    r.header = m.header;
    r.id = m.id;
    r.model_version = episodes.model_version();
    std::string error;
    std::vector<float> pred, ctxs;
    try {
      LookaheadQuery q;
      q.program = msgs::to_vector(m.program);
      q.context = msgs::to_vector(m.context);
      q.p0 = msgs::to_vector(m.p0);
      const rnn::Rollout roll = episodes.lookahead(q);
      r.p_dim = static_cast<uint32_t>(roll.p.rows());
      r.steps = static_cast<uint32_t>(roll.p.cols());
      for (Eigen::Index k = 0; k < roll.p.cols(); ++k) {
        for (Eigen::Index i = 0; i < roll.p.rows(); ++i) pred.push_back(static_cast<float>(roll.p(i, k)));
        for (Eigen::Index i = 0; i < roll.c.rows(); ++i) ctxs.push_back(static_cast<float>(roll.c(i, k)));
      }
    } catch (const std::exception& e) {
      ++refused;
      error = e.what();
      ctx.log->warn("refused lookahead request {}: {}", m.id, error);
    }
    msgs::borrow(r.predicted, pred);
    msgs::borrow(r.contexts, ctxs);
    r.error = error.data();
    replies.write(r);
  });
  models.start();
  inputs.start();
  commands.start();
  lookahead_in.start();
  ctx.ready(fmt::format("{} + {} -> {}", models.topic_name(), inputs.topic_name(), out.topic_name()));
  ctx.wait_for_shutdown();
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("stopped with model v{}, {} messages dropped", episodes.model_version(),
                models.dropped() + inputs.dropped() + commands.dropped() + lookahead_in.dropped() + refused);
  return 0;
}

}  // namespace situated::situator
