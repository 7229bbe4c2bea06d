#include "situated/situator/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::situator {

using namespace std::chrono_literals;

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
  uint64_t dropped = 0;

  dds::Reader<msgs::Model> models(ctx.participant, ctx.topic(t::kModel), t::qos(t::kModel, ls));
  dds::Reader<msgs::SensoryInput> inputs(ctx.participant, ctx.topic(t::kSensoryInput), t::qos(t::kSensoryInput, ls));
  auto on_model = [&] {
    std::lock_guard<std::mutex> lock(mu);
    models.take_each([&](const msgs::Model& m) {
      try {
        rnn::Sizes s{static_cast<int>(m.p_dim), static_cast<int>(m.c_dim), static_cast<int>(m.hidden)};
        Eigen::VectorXd params(m.params._length);
        for (uint32_t i = 0; i < m.params._length; ++i) params[i] = m.params._buffer[i];
        if (!params.allFinite()) throw std::invalid_argument("NaN or infinity in params");
        situator.emplace(rnn::ForwardModel(s, std::move(params)), cfg.situator);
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
  models.on_data_available(on_model);
  inputs.on_data_available(on_inputs);
  ctx.log->info("ready: {} + {} -> {}", models.topic_name(), inputs.topic_name(), out.topic_name());
  ctx.wait_for_shutdown();
  models.on_data_available([] {});
  inputs.on_data_available([] {});
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("stopped with model v{}, {} messages dropped", model_version, dropped);
  return 0;
}

}  // namespace situated::situator
