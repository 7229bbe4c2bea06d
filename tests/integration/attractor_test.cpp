// `situated experiment attractor` end to end on checkpoints made here (no learning, no DDS): a
// model whose weights are all zero has one fixed point (every context goes to 0.5: the answer
// is known), and a random model gives finite, in-range measurements. The t-maze's true graph is
// probed in-process. The last test learns first, over loopback DDS (domain 65).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>

#include "situated/kohonen_encoder/codebook_io.hpp"
#include "situated/model_trainer/checkpoint_io.hpp"
#include "situated/rnn/model.hpp"
#include "situated/som/lattice.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
namespace mt = situated::model_trainer;
namespace ke = situated::kohonen_encoder;
namespace rnn = situated::rnn;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;

namespace {

constexpr int kBeams = 24;  // the sensor driver's default profile

// A run's files as the learning experiment leaves them: state/trainer/model.ckpt,
// state/encoder/codebook.bin and learning.json (one event of the sequence is enough).
fs::path make_run(const fs::path& dir, const Eigen::VectorXd& params) {
  fs::create_directories(dir / "state" / "trainer");
  fs::create_directories(dir / "state" / "encoder");
  mt::Checkpoint c;
  c.sizes = rnn::sizes_defaults();
  c.params = params;
  c.train_mode = "test";
  c.samples = 1;
  c.version = 1;
  mt::save_checkpoint((dir / "state" / "trainer" / "model.ckpt").string(), c);
  ke::StoredCodebook cb;
  cb.codebook.shape.dims = 3;
  cb.codebook.shape.side = 6;
  cb.codebook.weights = 2.0 * (Eigen::MatrixXd::Random(situated::som::node_count(cb.codebook.shape), kBeams).array() + 1.0);
  cb.samples = 1;
  cb.version = 1;
  ke::save_codebook((dir / "state" / "encoder" / "codebook.bin").string(), cb);
  const json learning{{"workspace", "t-maze"},
                      {"sequence", json::array({{{"seq", 0}, {"x", 0}, {"p", {0.5, 0.5, 0.5, 0.3, 0.1}}}})},
                      {"options", {{"set", json::array()}}}};
  std::ofstream(dir / "learning.json") << learning.dump() << "\n";
  return dir;
}

json run_attractor(const fs::path& run, const fs::path& out, std::vector<std::string> extra) {
  std::vector<std::string> args{"experiment", "attractor", "--checkpoint", (run / "state" / "trainer" / "model.ckpt").string(),
                                "--sequence", (run / "learning.json").string(), "--out", out.string(), "--seed", "3",
                                "--steps", "600", "--drop", "100", "--contexts", "4"};
  args.insert(args.end(), extra.begin(), extra.end());
  fs::create_directories(out);  // the log goes there
  situated::launch::Process p = situated::test::start_situated(out, "situated.log", args);
  const std::optional<int> rc = p.wait(120s);
  EXPECT_TRUE(rc.has_value()) << "timed out";
  EXPECT_EQ(rc.value_or(-1), 0) << read_file(out / "situated.log");
  std::ifstream in(out / "attractor.json");
  EXPECT_TRUE(in.good()) << read_file(out / "situated.log");
  return in.good() ? json::parse(in) : json::object();
}

bool finite_in(const json& v, double lo, double hi) {
  return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= lo && v.get<double>() <= hi;
}

}  // namespace

TEST(AttractorExperiment, AFixedPointModelGivesOneSetOfDimensionZeroAndConvergedOrbits) {
  const fs::path base = out_dir("attractor-fixed");
  const fs::path run = make_run(base / "run", Eigen::VectorXd::Zero(rnn::param_layout(rnn::sizes_defaults()).size));
  const json j = run_attractor(run, base / "out", {"--program", "same", "--no-plot"});
  ASSERT_TRUE(j.contains("orbits")) << j.dump();
  ASSERT_EQ(j["orbits"].size(), 4u);
  for (const json& o : j["orbits"]) {
    // c_{n+1} = sigmoid(0) = 0.5 from the first step on.
    ASSERT_EQ(o["orbit"].size(), 2u);
    ASSERT_EQ(o["orbit"][0].size(), 500u);
    EXPECT_NEAR(o["orbit"][0][0].get<double>(), 0.5, 1e-9);
    EXPECT_NEAR(o["orbit"][1][499].get<double>(), 0.5, 1e-9);
    EXPECT_DOUBLE_EQ(o["scale"].get<double>(), 0.0);
    EXPECT_EQ(o["distinct_states"], 1);
    EXPECT_DOUBLE_EQ(o["correlation"]["dimension"].get<double>(), 0.0);
  }
  EXPECT_TRUE(j["between"]["same_invariant_set"].get<bool>());
  EXPECT_DOUBLE_EQ(j["between"]["max_normalised_mean_nn"].get<double>(), 0.0);
  EXPECT_EQ(j["pooled"]["distinct_states"], 1);
  EXPECT_EQ(j["synchrony"]["converged_at_step"], 1);
  // p-hat is the constant 0.5 too: one cluster, and the true graph of t-maze was probed.
  EXPECT_EQ(j["comparison"]["orbit_p_clusters"], 1);
  EXPECT_GE(j["environment"]["graph_nodes"].get<int>(), 8);
  EXPECT_GE(j["environment"]["recurrent_nodes"].get<int>(), 3);
  EXPECT_LE(j["environment"]["recurrent_nodes"].get<int>(), j["environment"]["graph_nodes"].get<int>());
  EXPECT_EQ(j["environment"]["events"], 600);
}

TEST(AttractorExperiment, ARandomModelGivesFiniteInRangeMeasuresAndFigures) {
  const fs::path base = out_dir("attractor-random");
  const fs::path run = make_run(base / "run", rnn::ForwardModel::random(rnn::sizes_defaults(), 2.0, 11).params());
  const json j = run_attractor(run, base / "out", {});
  ASSERT_TRUE(j.contains("orbits")) << j.dump();
  EXPECT_EQ(j["settings"]["steps"], 600);
  EXPECT_EQ(j["settings"]["drop"], 100);
  EXPECT_EQ(j["settings"]["program"], "independent");
  EXPECT_FALSE(j.contains("synchrony")) << "only with --program same";
  const double sqrt_c = 2.0;  // the diagonal of the context cube [0, 1]^4
  for (const json& o : j["orbits"]) {
    EXPECT_TRUE(finite_in(o["scale"], 0.0, sqrt_c));
    EXPECT_TRUE(finite_in(o["noise_floor"], 0.0, 1e6));
    EXPECT_TRUE(finite_in(o["correlation"]["dimension"], 0.0, 4.5));
    EXPECT_TRUE(finite_in(o["correlation"]["fit_r2"], 0.0, 1.0));
    EXPECT_LE(o["correlation"]["r_lo"].get<double>(), o["correlation"]["r_hi"].get<double>());
    for (const json& row : o["orbit"])
      for (const json& v : row) ASSERT_TRUE(finite_in(v, 0.0, 1.0));
  }
  EXPECT_EQ(j["between"]["pairs"].size(), 6u);  // 4 contexts: 6 pairs
  EXPECT_TRUE(finite_in(j["between"]["max_normalised_mean_nn"], 0.0, 1e6));
  EXPECT_TRUE(finite_in(j["between"]["ratio_to_floor"], 0.0, 1e8));
  EXPECT_TRUE(j["between"]["same_invariant_set"].is_boolean());
  EXPECT_TRUE(finite_in(j["pooled"]["correlation"]["dimension"], 0.0, 4.5));
  for (const char* f : {"share_orbit_steps_near_true_p", "share_orbit_steps_near_true_node_p",
                        "share_true_nodes_visited_by_orbit", "share_orbit_clusters_matching_a_true_node",
                        "share_env_steps_near_orbit_p"})
    EXPECT_TRUE(finite_in(j["comparison"][f], 0.0, 1.0)) << f;
  EXPECT_GE(j["comparison"]["orbit_p_clusters"].get<int>(), 1);
  EXPECT_GE(j["environment"]["distinct_nodes"].get<int>(), 3);
  EXPECT_GE(j["environment"]["graph_walk"]["distinct_nodes"].get<int>(), 3);
  for (const json& n : j["environment"]["nodes"])
    for (const json& v : n["p"]) EXPECT_TRUE(finite_in(v, 0.0, 1.0));
  EXPECT_GT(fs::file_size(base / "out" / "attractor_fig15.png"), 1000u);
  EXPECT_GT(fs::file_size(base / "out" / "attractor_measures.png"), 1000u);
}

TEST(AttractorExperiment, RefusesBadOptionsNamingThem) {
  const fs::path base = out_dir("attractor-bad");
  const fs::path run = make_run(base / "run", Eigen::VectorXd::Zero(rnn::param_layout(rnn::sizes_defaults()).size));
  situated::launch::Process p = situated::test::start_situated(
      base, "situated.log",
      {"experiment", "attractor", "--checkpoint", (run / "state" / "trainer" / "model.ckpt").string(), "--sequence",
       (run / "learning.json").string(), "--out", (base / "out").string(), "--program", "sometimes", "--no-plot"});
  const std::optional<int> rc = p.wait(60s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
  EXPECT_NE(read_file(base / "situated.log").find("--program: 'sometimes' is not independent or same"), std::string::npos) << read_file(base / "situated.log");
}

// The learning path: every service as a process over loopback DDS (domain 65), a small trial,
// then the measurements on the model it leaves.
TEST(AttractorExperiment, LearnsOverDdsThenMeasuresTheModelItLeaves) {
  const fs::path out = out_dir("attractor-learn");
  situated::launch::Process p = situated::test::start_situated(
      out, "situated.log",
      {"experiment", "attractor", "--workspace", "t-maze", "--seed", "2", "--trials", "30", "--tests", "1",
       "--iterations", "500", "--steps", "400", "--contexts", "3", "--domain", "65", "--timeout", "90", "--no-plot",
       "--out", out.string()});
  const std::optional<int> rc = p.wait(120s);
  ASSERT_TRUE(rc.has_value()) << "timed out";
  ASSERT_EQ(*rc, 0) << read_file(out / "situated.log");
  EXPECT_TRUE(fs::exists(out / "learning.json"));
  EXPECT_TRUE(fs::exists(out / "state" / "trainer" / "model.ckpt"));
  std::ifstream in(out / "attractor.json");
  const json j = json::parse(in);
  ASSERT_EQ(j["learning"].size(), 1u);
  EXPECT_EQ(j["learning"][0]["samples"], 30);
  EXPECT_EQ(j["workspace"], "t-maze");
  ASSERT_EQ(j["orbits"].size(), 3u);
  EXPECT_EQ(j["orbits"][0]["orbit"][0].size(), 300u);
  EXPECT_TRUE(finite_in(j["between"]["ratio_to_floor"], 0.0, 1e8));
  EXPECT_TRUE(finite_in(j["pooled"]["correlation"]["dimension"], 0.0, 4.5));
  EXPECT_TRUE(finite_in(j["comparison"]["share_orbit_steps_near_true_p"], 0.0, 1.0));
  EXPECT_GE(j["environment"]["graph_nodes"].get<int>(), 8);
}
