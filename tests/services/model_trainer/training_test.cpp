#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"
#include "situated/core/random.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/model_trainer/training.hpp"

namespace fs = std::filesystem;
namespace mt = situated::model_trainer;
namespace rnn = situated::rnn;

namespace {
// A 4-state ring with a binary choice: x = 1 skips a state. Each state shows a fixed p.
rnn::Dataset ring(int n, uint64_t seed) {
  situated::Rng rng(seed);
  const double emit[4][5] = {{0.1, 0.1, 0.9, 0.3, 0.1},
                             {0.9, 0.1, 0.1, 0.5, 0.1},
                             {0.1, 0.9, 0.1, 0.7, 0.9},
                             {0.5, 0.5, 0.5, 0.2, 0.1}};
  rnn::Dataset d;
  d.p.resize(5, n);
  d.x.resize(n);
  int s = 0;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 5; ++i) d.p(i, k) = emit[s][i];
    d.x[k] = rng.bernoulli(0.5) ? 1.0 : 0.0;
    s = (s + 1 + static_cast<int>(d.x[k])) % 4;
  }
  return d;
}
fs::path temp(const std::string& name) { return situated::test::scratch_file(name); }
}  // namespace

TEST(TrainingProtocol, RestartsUntilTheTargetAndIsReproducible) {
  const rnn::Dataset d = ring(90, 3);
  mt::ProtocolConfig cfg = mt::default_protocol_config();
  cfg.train.iterations = 1500;
  cfg.max_runs = 3;
  cfg.target_mse = 1e-9;  // unreachable: every run is made, the best one kept
  const mt::ProtocolResult a = mt::train_protocol(d, rnn::sizes_defaults(), cfg);
  EXPECT_EQ(a.runs, 3);
  EXPECT_EQ(a.total_iterations, 3 * 1500);
  EXPECT_FALSE(a.converged);
  cfg.target_mse = 0.05;  // easy: the first run suffices
  const mt::ProtocolResult b = mt::train_protocol(d, rnn::sizes_defaults(), cfg);
  EXPECT_EQ(b.runs, 1);
  EXPECT_TRUE(b.converged);
  EXPECT_LE(b.best.mse_per_output_unit, 0.05);
  const mt::ProtocolResult c = mt::train_protocol(d, rnn::sizes_defaults(), cfg);
  EXPECT_EQ(b.best.trained.model.params(), c.best.trained.model.params());
}

TEST(Checkpoint, RoundTripAndNamedErrors) {
  mt::Checkpoint c;
  c.sizes = rnn::sizes_defaults();
  c.params = rnn::ForwardModel::random(c.sizes, 0.3, 5).params();
  c.c0 = Eigen::MatrixXd::Constant(4, 13, 0.5);
  c.train_mode = "closed_loop_free_c0";
  c.iterations = 40000;
  c.restarts = 1;
  c.samples = 193;
  c.version = 3;
  c.last_request = {7, 150};
  const fs::path p = temp("m.ckpt");
  mt::save_checkpoint(p.string(), c);
  const mt::Checkpoint r = mt::load_checkpoint(p.string());
  EXPECT_EQ(r.params, c.params);
  EXPECT_EQ(r.c0, c.c0);
  EXPECT_EQ(r.sizes, c.sizes);
  EXPECT_EQ(r.version, 3u);
  EXPECT_EQ(r.last_request, c.last_request);
  EXPECT_NO_THROW(mt::model_of(r));

  auto error_of = [&] {
    try {
      mt::load_checkpoint(p.string());
    } catch (const mt::CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  mt::Checkpoint wrong = c;
  wrong.sizes.hidden = 7;  // params no longer fit the declared net
  mt::save_checkpoint(p.string(), wrong);
  EXPECT_NE(error_of().find("field 'params'"), std::string::npos) << error_of();
  mt::Checkpoint nan = c;
  nan.params[3] = std::nan("");
  mt::save_checkpoint(p.string(), nan);
  EXPECT_NE(error_of().find("NaN"), std::string::npos);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << "SITREC1\n\x05";
  EXPECT_NE(error_of().find("truncated"), std::string::npos) << error_of();
}
