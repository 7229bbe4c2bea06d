#include "situated/model_trainer/node.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/model_trainer/dataset_io.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/store_health.hpp"
#include "situated/service/subscription.hpp"

namespace situated::model_trainer {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  rnn::TrainConfig& t = c.protocol.train;
  p.add("sizes.p", &c.sizes.p, "sensory units P (paper: 5)");
  p.add("sizes.c", &c.sizes.c, "context units C (paper: 4)");
  p.add("sizes.hidden", &c.sizes.hidden, "hidden units H (paper: 12)");
  p.add("train.mode", &c.mode, "closed_loop_free_c0 (the paper), warmup_closed_loop, teacher_forced");
  p.add("train.window", &t.window, "samples per sub-sequence (paper: 15)");
  p.add("train.warmup", &t.warmup, "warmup_closed_loop: open-loop steps before the closed loop");
  p.add("train.lookahead", &t.lookahead, "warmup_closed_loop: closed-loop steps after the warmup");
  p.add("train.adam", &t.adam, "Adam instead of momentum (learning_rate is Adam's step then, ~0.01)");
  p.add("train.stride", &t.stride, "samples between window starts (0: the window length, no overlap, the paper)");
  p.add("train.iterations", &t.iterations, "BPTT iterations per run (paper: 20000)");
  p.add("train.learning_rate", &t.learning_rate, "gradient step");
  p.add("train.momentum", &t.momentum, "momentum of the gradient descent");
  p.add("train.clip_norm", &t.clip_norm, "global L2 norm the gradient is clipped to");
  p.add("train.init_scale", &t.init_scale, "initial weights uniform in +-init_scale");
  p.add("train.weight_decay", &t.weight_decay, "L2 penalty per weight: weight_decay * theta added to each gradient (0: off, the paper)");
  p.add("train.input_noise", &t.input_noise, "std of Gaussian noise on the actual p fed in, fresh every iteration (0: off, the paper)");
  p.add("train.seed", &t.seed, "seed of the first run (run r uses seed + r)");
  p.add("target_mse", &c.protocol.target_mse, "runs repeat from fresh weights while MSE per output unit exceeds this (paper: 0.01)");
  p.add("max_runs", &c.protocol.max_runs, "runs at most per training (the best is kept)");
  p.add("train_at", &c.train_at, "comma-separated dataset sizes at which to train (paper: 49,102,193)");
  p.add("state_dir", &c.state_dir, "keep dataset.rec, model.ckpt and trials.jsonl here (empty: memory only)");
}

namespace {
std::set<size_t> parse_sizes(const std::string& text) {
  std::set<size_t> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part.empty()) continue;
    size_t used = 0;
    long v = 0;
    try {
      v = std::stol(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || v < 2) throw std::invalid_argument("train_at: '" + part + "' is not a size >= 2");
    out.insert(static_cast<size_t>(v));
  }
  return out;
}
}  // namespace

void validate(NodeConfig& c) {
  rnn::validate(c.sizes);
  if (c.mode == "closed_loop_free_c0") c.protocol.train.mode = rnn::TrainMode::kClosedLoopFreeC0;
  else if (c.mode == "warmup_closed_loop") c.protocol.train.mode = rnn::TrainMode::kWarmupClosedLoop;
  else if (c.mode == "teacher_forced") c.protocol.train.mode = rnn::TrainMode::kTeacherForced;
  else throw std::invalid_argument("train.mode: unknown mode '" + c.mode + "'");
  parse_sizes(c.train_at);
  if (c.protocol.max_runs < 1) throw std::invalid_argument("max_runs must be >= 1");
}

int run(service::Context& ctx, const NodeConfig& cfg) {
  namespace t = msgs::topics;
  const bool ls = ctx.lockstep;
  const std::set<size_t> train_at = parse_sizes(cfg.train_at);
  dds::Writer<msgs::Model> model_out(ctx.participant, ctx.topic(t::kModel), t::qos(t::kModel, ls));

  std::mutex mu;
  std::condition_variable cv;
  std::vector<SampleRecord> samples;
  std::unique_ptr<DatasetWriter> dataset;
  std::optional<Checkpoint> current;
  uint32_t run_id = 0;
  int64_t last_seq = -1;
  uint64_t duplicates = 0, missing = 0;  // missing: sequence numbers skipped within a run
  const fs::path dir = cfg.state_dir;
  if (!cfg.state_dir.empty()) {
    fs::create_directories(dir);
    const std::string path = (dir / "dataset.rec").string();
    if (fs::exists(path)) samples = load_dataset(path).samples;
    dataset = std::make_unique<DatasetWriter>(path, static_cast<uint32_t>(cfg.sizes.p));
    if (dataset->torn_note()) ctx.log->warn("{}", *dataset->torn_note());
    if (fs::exists(dir / "model.ckpt")) current = load_checkpoint((dir / "model.ckpt").string());
    if (!samples.empty()) {
      run_id = samples.back().run;
      last_seq = samples.back().seq;
    }
    ctx.log->info("state in {}: {} samples, {}", cfg.state_dir, samples.size(),
                  current ? "model v" + std::to_string(current->version) : std::string("no model"));
  }

  auto publish = [&](const Checkpoint& c) {
    msgs::Model m{};
    m.version = c.version;
    m.codebook_version = c.codebook_version;
    m.p_dim = static_cast<uint32_t>(c.sizes.p);
    m.c_dim = static_cast<uint32_t>(c.sizes.c);
    m.hidden = static_cast<uint32_t>(c.sizes.hidden);
    m.mse_per_output_unit = c.mse_per_output_unit;
    m.samples = c.samples;
    m.iterations = c.iterations;
    m.runs = c.restarts + 1;
    m.train_seconds = c.train_seconds;
    m.request_id = c.request_id;
    std::string mode = c.train_mode;
    m.train_mode = mode.data();
    std::vector<double> params(c.params.data(), c.params.data() + c.params.size());
    msgs::borrow(m.params, params);
    model_out.write(m);
  };
  if (current) publish(*current);
  TrainingQueue queue(train_at, samples.size(), current ? current->last_request : RequestKey{});

  // Training on its own thread: the DDS delivery thread keeps accepting samples meanwhile.
  bool stopping = false;
  uint32_t codebook_version = 0;
  std::thread worker([&] {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait(lock, [&] { return stopping || queue.queued() > 0; });
      if (stopping) return;
      const TrainingJob job = *queue.next();
      const size_t n = job.samples;
      rnn::Dataset data;
      data.p.resize(cfg.sizes.p, static_cast<Eigen::Index>(n));
      data.x.resize(static_cast<Eigen::Index>(n));
      for (size_t k = 0; k < n; ++k) {
        for (int i = 0; i < cfg.sizes.p; ++i) data.p(i, static_cast<Eigen::Index>(k)) = samples[k].p[static_cast<size_t>(i)];
        data.x[static_cast<Eigen::Index>(k)] = samples[k].x;
      }
      const uint32_t cb_version = codebook_version;
      lock.unlock();
      ctx.log->info("training on {} samples ({}, {} iterations per run)", n, cfg.mode, cfg.protocol.train.iterations);
      const ProtocolResult r = train_protocol(data, cfg.sizes, cfg.protocol, [&](int run, int it, double loss) {
        if (it % 5000 == 0) ctx.log->debug("run {} iteration {} loss {:.4f}", run, it, loss);
      });
      lock.lock();
      Checkpoint c;
      c.sizes = cfg.sizes;
      c.params = r.best.trained.model.params();
      c.c0 = r.best.trained.c0;
      c.train_mode = cfg.mode;
      c.iterations = static_cast<uint64_t>(r.total_iterations);
      c.train_seconds = r.seconds;
      c.request_id = job.request_id;
      queue.finished(job);
      c.last_request = queue.last_request();
      c.restarts = static_cast<uint32_t>(r.runs - 1);
      c.mse_per_output_unit = r.best.mse_per_output_unit;
      c.samples = static_cast<uint32_t>(n);
      c.seed = cfg.protocol.train.seed;
      c.version = current ? current->version + 1 : 1;
      c.codebook_version = cb_version;
      current = c;
      ctx.log->info("model v{}: {} samples, {} runs, {} iterations in all, MSE per output unit {:.4f}{}, {:.1f}s",
                    c.version, n, r.runs, r.total_iterations, c.mse_per_output_unit,
                    r.converged ? "" : " (above the target)", r.seconds);
      if (!cfg.state_dir.empty()) {
        save_checkpoint((dir / "model.ckpt").string(), c);
        nlohmann::json j{{"version", c.version},           {"samples", n},
                         {"iterations", r.total_iterations}, {"runs", r.runs},
                         {"restarts", r.runs - 1},          {"mse_per_output_unit", c.mse_per_output_unit},
                         {"converged", r.converged},        {"train_seconds", r.seconds},
                         {"mode", cfg.mode},                {"codebook_version", cb_version},
                         {"request_id", job.request_id}};
        std::ofstream(dir / "trials.jsonl", std::ios::app) << j.dump() << "\n";
      }
      publish(c);
    }
  });

  service::Subscription<msgs::TrainRequest> requests(ctx, t::kTrainRequest, "train request", mu, [&](const msgs::TrainRequest& m) {
    const RequestOutcome outcome = queue.request(m.id, m.samples);
    if (outcome == RequestOutcome::kInvalid)
      throw service::Dropped(fmt::format("{} ({} samples): {}", m.id, m.samples, to_string(outcome)));
    ctx.log->info("train request {}: {} samples ({} now): {}", m.id, m.samples, samples.size(), to_string(outcome));
    if (outcome == RequestOutcome::kQueued) cv.notify_one();
  });
  requests.start();
  // A sample counts once it is on disk. While the dataset cannot be written (a full disk),
  // samples are dropped, the file stays whole and the service says so on /health.
  service::StoreHealth store(ctx, "samples");
  service::Subscription<msgs::SensoryInput> in(ctx, t::kSensoryInput, "a sample", mu, [&](const msgs::SensoryInput& m) {
    SampleRecord s;
    s.seq = m.seq;
    s.stamp = msgs::from_stamp(m.header.stamp);
    const auto p = msgs::as_span(m.p);
    s.p.assign(p.begin(), p.end());
    s.x = m.decision;
    s.kind = m.kind;
    // A sequence number that goes back to 0 is a new wandering run; any other step back is
    // a repeat of a sample already accepted.
    if (static_cast<int64_t>(m.seq) <= last_seq) {
      if (m.seq != 0) {
        ++duplicates;
        return;
      }
      ++run_id;
      last_seq = -1;
    }
    s.run = run_id;
    validate_sample(s, static_cast<uint32_t>(cfg.sizes.p), "sensory input " + std::to_string(m.seq));
    if (dataset) store.write([&] { dataset->append(s); });
    missing += static_cast<uint64_t>(static_cast<int64_t>(m.seq) - last_seq - 1);  // 0 unless events were skipped
    last_seq = m.seq;
    codebook_version = m.codebook_version;
    samples.push_back(std::move(s));
    if (queue.samples_now(samples.size())) cv.notify_one();
  });
  in.start();
  {
    std::lock_guard<std::mutex> lock(mu);
    store.ready(fmt::format("{} -> {}, training {}", in.topic_name(), model_out.topic_name(),
                            cfg.train_at.empty() ? "on request only" : "at " + cfg.train_at + " samples"));
  }
  ctx.wait_for_shutdown();
  uint64_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(mu);
    stopping = true;
    dropped = in.dropped() + requests.dropped();
  }
  cv.notify_one();
  worker.join();
  ctx.log->info("{} samples, {} dropped, {} repeats ignored, {} missing", samples.size(), dropped, duplicates, missing);
  return 0;
}

}  // namespace situated::model_trainer
