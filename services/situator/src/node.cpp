#include "situated/situator/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/model.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::situator {

using namespace std::chrono_literals;

namespace {
// A request's motor program: each unit 0 or 1, at most kMaxLookahead steps.
constexpr uint32_t kMaxLookahead = 1000;  // steps; a bound on the reply's size, far above tau_max = 15
std::vector<double> lookahead_program(const msgs::LookaheadRequest& m) {
  if (m.program._length == 0 || m.program._length > kMaxLookahead)
    throw std::invalid_argument("program: " + std::to_string(m.program._length) + " steps (1.." +
                                std::to_string(kMaxLookahead) + ")");
  std::vector<double> x(m.program._length);
  for (uint32_t k = 0; k < m.program._length; ++k) {
    if (m.program._buffer[k] > 1) throw std::invalid_argument("program[" + std::to_string(k) + "] is not 0 or 1");
    x[k] = m.program._buffer[k];
  }
  return x;
}
Eigen::VectorXd finite_vector(const dds_sequence_float& s, int n, const char* field) {
  if (static_cast<int>(s._length) != n)
    throw std::invalid_argument(std::string(field) + ": " + std::to_string(s._length) + " units, the model has " +
                                std::to_string(n));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = s._buffer[i];
  if (!v.allFinite()) throw std::invalid_argument(std::string(field) + ": NaN or infinity");
  return v;
}
}  // namespace

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  p.add("threshold", &c.situator.threshold, "per-unit |p - p-hat| below which a prediction is good (paper: 0.15)");
  p.add("successes", &c.situator.successes, "good predictions in succession to be situated (paper: 2)");
  p.add("context_lo", &c.situator.context_lo, "the random initial context is uniform in [lo, hi]");
  p.add("context_hi", &c.situator.context_hi, "upper end of the random initial context");
  p.add("seed", &c.situator.seed, "seeds the initial contexts");
}

int run(service::Context& ctx, const NodeConfig& cfg) {
  namespace t = msgs::topics;
  const bool ls = ctx.lockstep;
  dds::Writer<msgs::Situation> out(ctx.participant, ctx.topic(t::kSituation), t::qos(t::kSituation, ls));
  std::mutex mu;
  std::optional<Situator> situator;
  uint32_t model_version = 0;
  uint32_t episode = 0;            // id of the last reset command
  uint64_t dropped = 0;
  dds::Writer<msgs::LookaheadReply> replies(ctx.participant, ctx.topic(t::kLookaheadReply),
                                            t::qos(t::kLookaheadReply, ls));

  dds::Reader<msgs::Model> models(ctx.participant, ctx.topic(t::kModel), t::qos(t::kModel, ls));
  dds::Reader<msgs::SensoryInput> inputs(ctx.participant, ctx.topic(t::kSensoryInput), t::qos(t::kSensoryInput, ls));
  auto on_model = [&] {
    std::lock_guard<std::mutex> lock(mu);
    models.take_each([&](const msgs::Model& m) {
      try {
        situator.emplace(msgs::forward_model(m), cfg.situator);
        const rnn::Sizes& s = situator->model().sizes();
        model_version = m.version;
        ctx.log->info("model v{} ({}-{}-{}): situating from a random context", m.version, s.p + 1 + s.c, s.hidden,
                      s.p + s.c);
      } catch (const std::exception& e) {
        ++dropped;
        ctx.log->warn("dropped a model: {}", e.what());
      }
    });
  };
  auto on_inputs = [&] {
    std::lock_guard<std::mutex> lock(mu);
    inputs.take_each([&](const msgs::SensoryInput& m) {
      if (!situator) return;  // nothing to predict with yet
      Eigen::VectorXd p(m.p._length);
      for (uint32_t i = 0; i < m.p._length; ++i) p[i] = m.p._buffer[i];
      if (p.size() != situator->model().sizes().p || !p.allFinite() || m.decision > 1) {
        ++dropped;
        ctx.log->warn("dropped sensory input {}: {} units (model {}), finite {}, decision {}", m.seq, p.size(),
                      situator->model().sizes().p, p.allFinite(), m.decision);
        return;
      }
      const bool was = situator->situated();
      const Observation o = situator->observe(p, m.decision);
      if (o.situated != was)
        ctx.log->info("event {}: {} after {} steps", m.seq, o.situated ? "situated" : "lost the situation", o.steps);
      msgs::Situation s{};
      s.header = m.header;
      s.seq = m.seq;
      s.situated = o.situated;
      s.steps = static_cast<uint32_t>(o.steps);
      s.model_version = model_version;
      s.episode = episode;
      s.decision = m.decision;
      s.awaiting_plan = m.awaiting_plan;
      std::vector<float> c(o.context.data(), o.context.data() + o.context.size());
      std::vector<float> pv(p.data(), p.data() + p.size());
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
    });
  };
  dds::Reader<msgs::SituatorCommand> commands(ctx.participant, ctx.topic(t::kSituatorCommand),
                                               t::qos(t::kSituatorCommand, ls));
  auto on_commands = [&] {
    std::lock_guard<std::mutex> lock(mu);
    commands.take_each([&](const msgs::SituatorCommand& m) {
      if (m.action != msgs::situator_command::kReset || m.id == 0) {
        ++dropped;
        ctx.log->warn("dropped situator command {}: unknown action {} or id 0", m.id, m.action);
        return;
      }
      episode = m.id;
      if (situator) situator->restart();
      ctx.log->debug("episode {}: situating again from a random context", episode);
    });
  };
  dds::Reader<msgs::LookaheadRequest> lookahead_in(ctx.participant, ctx.topic(t::kLookaheadRequest),
                                                   t::qos(t::kLookaheadRequest, ls));
  auto on_lookahead = [&] {
    std::lock_guard<std::mutex> lock(mu);
    lookahead_in.take_each([&](const msgs::LookaheadRequest& m) {
      msgs::LookaheadReply r{};
      r.header = m.header;
      r.id = m.id;
      r.model_version = model_version;
      std::string error;
      std::vector<float> pred, ctxs;
      try {
        const std::vector<double> program = lookahead_program(m);
        if (!situator) throw std::invalid_argument("no model yet");
        const rnn::Sizes& s = situator->model().sizes();
        rnn::Rollout roll;
        if (m.context._length == 0 && m.p0._length == 0) {
          roll = situator->lookahead(program);
        } else {
          const Eigen::VectorXd c0 = finite_vector(m.context, s.c, "context");
          const Eigen::VectorXd p0 = finite_vector(m.p0, s.p, "p0");
          const Eigen::Map<const Eigen::VectorXd> x(program.data(), static_cast<Eigen::Index>(program.size()));
          roll = rnn::lookahead(situator->model(), p0, c0, x);
        }
        r.p_dim = static_cast<uint32_t>(s.p);
        r.steps = static_cast<uint32_t>(program.size());
        for (Eigen::Index k = 0; k < roll.p.cols(); ++k) {
          for (Eigen::Index i = 0; i < roll.p.rows(); ++i) pred.push_back(static_cast<float>(roll.p(i, k)));
          for (Eigen::Index i = 0; i < roll.c.rows(); ++i) ctxs.push_back(static_cast<float>(roll.c(i, k)));
        }
      } catch (const std::exception& e) {
        ++dropped;
        error = e.what();
        ctx.log->warn("refused lookahead request {}: {}", m.id, error);
      }
      msgs::borrow(r.predicted, pred);
      msgs::borrow(r.contexts, ctxs);
      r.error = error.data();
      replies.write(r);
    });
  };
  models.on_data_available(on_model);
  inputs.on_data_available(on_inputs);
  commands.on_data_available(on_commands);
  lookahead_in.on_data_available(on_lookahead);
  ctx.ready(fmt::format("{} + {} -> {}", models.topic_name(), inputs.topic_name(), out.topic_name()));
  ctx.wait_for_shutdown();
  models.on_data_available([] {});
  inputs.on_data_available([] {});
  commands.on_data_available([] {});
  lookahead_in.on_data_available([] {});
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("stopped with model v{}, {} messages dropped", model_version, dropped);
  return 0;
}

}  // namespace situated::situator
