#include "situated/kohonen_encoder/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <mutex>

#include "learning.pb.h"
#include "situated/kohonen_encoder/codebook_io.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/store_health.hpp"
#include "situated/service/subscription.hpp"
#include "situated/som/codebook.hpp"
#include "situated/store/record_file.hpp"

namespace situated::kohonen_encoder {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  p.add("lattice.dims", &c.lattice.dims, "l, dimensions of the Kohonen lattice (paper: 3)");
  p.add("lattice.side", &c.lattice.side, "m, nodes per side (paper: 6)");
  p.add("train.rule", &c.rule, "online (Kohonen's rule, decaying rate and neighbourhood) or batch");
  p.add("train.init", &c.init, "pca (grid over the first l principal components) or random (samples)");
  p.add("train.metric", &c.metric,
        "euclidean (the paper) or manhattan (L1, beyond the paper): the distance of the winner search, in training and "
        "in encoding (kept with the codebook)");
  p.add("train.epochs", &c.train.epochs, "passes over the profiles");
  p.add("train.alpha0", &c.train.alpha0, "learning rate at the start (online rule)");
  p.add("train.alpha1", &c.train.alpha1, "learning rate at the end (online rule)");
  p.add("train.sigma0", &c.train.sigma0, "lattice units, neighbourhood width at the start");
  p.add("train.sigma1", &c.train.sigma1, "lattice units, neighbourhood width at the end");
  p.add("train.seed", &c.train.seed, "seeds the random initialisation and the shuffles");
  p.add("train_after", &c.train_after, "profiles collected before the map is trained");
  p.add("encoding.address_lo", &c.encoding.address.lo, "sigmoid-range value of lattice coordinate 0");
  p.add("encoding.address_hi", &c.encoding.address.hi, "sigmoid-range value of lattice coordinate m-1");
  p.add("encoding.distance_scale", &c.encoding.distance_scale, "m, travel distance mapped to address_hi");
  p.add("encoding.soft_address", &c.encoding.soft_address,
        "m, > 0: p^r is the mean of the node addresses weighted by a Gaussian of this width around the winner's distance "
        "(beyond the paper); 0: the winner's address");
  p.add("encoding.terminal_flag", &c.encoding.terminal_flag, "the fifth sensory unit: a terminal-point flag");
  p.add("state_dir", &c.state_dir, "keep profiles.rec and codebook.bin here (empty: memory only)");
}

void validate(NodeConfig& c) {
  som::validate(c.lattice);
  if (c.rule == "online") c.train.rule = som::TrainRule::kOnline;
  else if (c.rule == "batch") c.train.rule = som::TrainRule::kBatch;
  else throw std::invalid_argument("train.rule must be online or batch, got '" + c.rule + "'");
  if (c.init == "pca") c.train.init = som::InitMethod::kLinearPca;
  else if (c.init == "random") c.train.init = som::InitMethod::kRandomSamples;
  else throw std::invalid_argument("train.init must be pca or random, got '" + c.init + "'");
  if (c.metric == "euclidean") c.train.metric = som::Metric::kEuclidean;
  else if (c.metric == "manhattan") c.train.metric = som::Metric::kManhattan;
  else throw std::invalid_argument("train.metric must be euclidean or manhattan, got '" + c.metric + "'");
  som::validate(c.train);
  validate(c.encoding);
  if (c.train_after < 1) throw std::invalid_argument("train_after must be >= 1");
}

namespace {
struct Profile {
  proto::ProfileRecord rec;
};
const char* check_event(const msgs::BranchEvent& e) {
  if (e.profile._length == 0) return "empty profile";
  for (uint32_t i = 0; i < e.profile._length; ++i)
    if (!std::isfinite(e.profile._buffer[i])) return "NaN or inf in the profile";
  if (!std::isfinite(e.travel_distance) || e.travel_distance < 0.0f) return "travel_distance not finite and >= 0";
  if (e.kind > 1) return "unknown kind";
  if (e.decision > 1) return "decision not 0 or 1";
  return nullptr;
}
}  // namespace

int run(service::Context& ctx, const NodeConfig& cfg) {
  namespace t = msgs::topics;
  const bool ls = ctx.lockstep;
  dds::Writer<msgs::SensoryInput> out(ctx.participant, ctx.topic(t::kSensoryInput), t::qos(t::kSensoryInput, ls));
  dds::Writer<msgs::Codebook> cb_out(ctx.participant, ctx.topic(t::kCodebook), t::qos(t::kCodebook, ls));

  std::mutex mu;
  std::vector<proto::ProfileRecord> profiles;
  std::optional<StoredCodebook> codebook;
  size_t encoded = 0;  // profiles[0..encoded) have been published as sensory inputs
  std::unique_ptr<store::RecordWriter> profile_log;
  const std::string cb_path = cfg.state_dir.empty() ? "" : (fs::path(cfg.state_dir) / "codebook.bin").string();
  if (!cfg.state_dir.empty()) {
    fs::create_directories(cfg.state_dir);
    const std::string log_path = (fs::path(cfg.state_dir) / "profiles.rec").string();
    profile_log = std::make_unique<store::RecordWriter>(log_path);
    if (profile_log->torn_note()) ctx.log->warn("{}", *profile_log->torn_note());
    for (const std::string& r : store::read_records(log_path).records) {
      proto::ProfileRecord rec;
      if (!rec.ParseFromString(r)) throw std::runtime_error(log_path + ": a record is not a ProfileRecord");
      profiles.push_back(std::move(rec));
    }
    if (fs::exists(cb_path)) codebook = load_codebook(cb_path);
    ctx.log->info("state in {}: {} profiles, {}", cfg.state_dir, profiles.size(),
                  codebook ? "codebook v" + std::to_string(codebook->version) : std::string("no codebook"));
    encoded = profiles.size();  // what a previous run published stays published
  }

  auto publish_codebook = [&] {
    const StoredCodebook& c = *codebook;
    msgs::Codebook m{};
    m.version = c.version;
    m.dims = static_cast<uint32_t>(c.codebook.shape.dims);
    m.side = static_cast<uint32_t>(c.codebook.shape.side);
    m.input_dim = static_cast<uint32_t>(c.codebook.dimension());
    m.address_lo = c.address.lo;
    m.address_hi = c.address.hi;
    m.manhattan = c.codebook.metric == som::Metric::kManhattan;
    // Node-major, as the protobuf file holds it.
    std::vector<double> w(static_cast<size_t>(c.codebook.weights.size()));
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        w.data(), c.codebook.weights.rows(), c.codebook.weights.cols()) = c.codebook.weights;
    msgs::borrow(m.weights, w);
    cb_out.write(m);
  };
  auto encode_pending = [&] {
    EncodingConfig ec = cfg.encoding;
    ec.address = codebook->address;
    for (; encoded < profiles.size(); ++encoded) {
      const proto::ProfileRecord& r = profiles[encoded];
      Eigen::VectorXd v(r.profile_size());
      for (int i = 0; i < r.profile_size(); ++i) v[i] = r.profile(i);
      if (v.size() != codebook->codebook.dimension()) {
        ctx.log->warn("event {}: profile of {} values, the codebook has {}: not encoded", r.seq(), v.size(),
                      codebook->codebook.dimension());
        continue;
      }
      const Encoded e = encode(codebook->codebook, v, r.travel_distance(), r.kind() == msgs::branch_event::kTerminal, ec);
      msgs::SensoryInput m{};
      m.header.stamp = msgs::to_stamp(r.stamp());
      m.seq = r.seq();
      m.kind = static_cast<uint8_t>(r.kind());
      m.decision = static_cast<uint8_t>(r.decision());
      m.awaiting_plan = r.awaiting_plan();
      m.winner = static_cast<uint32_t>(e.winner);
      m.codebook_version = codebook->version;
      std::vector<float> p(e.p.data(), e.p.data() + e.p.size());
      msgs::borrow(m.p, p);
      out.write(m);
    }
  };
  auto train = [&] {
    Eigen::MatrixXd samples(static_cast<Eigen::Index>(profiles.size()), profiles.front().profile_size());
    for (size_t i = 0; i < profiles.size(); ++i)
      for (int k = 0; k < samples.cols(); ++k)
        samples(static_cast<Eigen::Index>(i), k) = k < profiles[i].profile_size() ? profiles[i].profile(k) : 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    StoredCodebook c;
    c.codebook = som::train(samples, cfg.lattice, cfg.train);
    const som::Quality q = som::quality(c.codebook, samples);
    c.address = cfg.encoding.address;
    c.quantization_error = q.quantisation_error;
    c.topographic_error = q.topographic_error;
    c.samples = static_cast<uint32_t>(profiles.size());
    c.seed = cfg.train.seed;
    c.version = codebook ? codebook->version + 1 : 1;
    codebook = std::move(c);
    ctx.log->info("trained the {}^{} map on {} profiles in {:.2f}s: quantisation error {:.3f} m, topographic error {:.3f}",
                  cfg.lattice.side, cfg.lattice.dims, profiles.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), q.quantisation_error,
                  q.topographic_error);
    if (!cb_path.empty()) save_codebook(cb_path, *codebook);
    publish_codebook();
    encoded = 0;  // encode everything collected so far, in order
  };

  if (codebook) publish_codebook();
  // A profile counts once it is in the log (a full disk: dropped, the log stays whole).
  service::StoreHealth store(ctx, "profiles");
  service::Subscription<msgs::BranchEvent> in(ctx, t::kBranchEvent, "a branch event", mu, [&](const msgs::BranchEvent& e) {
    if (const char* why = check_event(e)) throw service::Dropped(why);
    proto::ProfileRecord r;
    r.set_seq(e.seq);
    r.set_stamp(msgs::from_stamp(e.header.stamp));
    r.set_kind(e.kind);
    r.set_decision(e.decision);
    r.set_travel_distance(e.travel_distance);
    r.set_awaiting_plan(e.awaiting_plan);
    for (float v : msgs::as_span(e.profile)) r.add_profile(v);
    if (profile_log) store.write([&] { profile_log->append(r.SerializeAsString()); });
    profiles.push_back(std::move(r));
  });
  in.start([&] {
    if (!codebook && profiles.size() >= cfg.train_after) train();
    if (codebook) encode_pending();
  });
  {
    std::lock_guard<std::mutex> lock(mu);
    store.ready(fmt::format("{} -> {} (+ {}), training after {} profiles", in.topic_name(), out.topic_name(),
                            cb_out.topic_name(), cfg.train_after));
  }
  ctx.wait_for_shutdown();
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("{} profiles, {} encoded, {} dropped", profiles.size(), encoded, in.dropped());
  return 0;
}

}  // namespace situated::kohonen_encoder
