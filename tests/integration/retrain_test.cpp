// situated experiment retrain end to end (no DDS): Table 1 offline from recorded sequences
// (synthetic learning.json files of a 6-place environment), the same numbers on a second call,
// an ensemble, and bad input refused with the file or option named.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "situated/core/random.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

// A learning.json with only what retrain reads: the seed and the sensory-motor sequence of a
// robot branching at random among 6 places with their own images.
void write_run(const fs::path& dir, std::uint64_t seed, std::size_t events) {
  const double image[6][5] = {{0.1, 0.1, 0.1, 0.3, 0.1}, {0.9, 0.1, 0.5, 0.5, 0.1}, {0.5, 0.9, 0.1, 0.2, 0.1},
                              {0.1, 0.5, 0.9, 0.7, 0.9}, {0.9, 0.9, 0.5, 0.4, 0.1}, {0.5, 0.1, 0.9, 0.6, 0.1}};
  const int next[6][2] = {{1, 2}, {3, 4}, {5, 0}, {2, 1}, {0, 5}, {4, 3}};
  situated::Rng rng(seed);
  json seq = json::array();
  int place = 0;
  for (std::size_t i = 0; i < events; ++i) {
    const int x = rng.uniform() < 0.5 ? 0 : 1;
    seq.push_back({{"seq", i}, {"x", x}, {"p", std::vector<double>(image[place], image[place] + 5)}});
    place = next[place][x];
  }
  fs::create_directories(dir);
  std::ofstream(dir / "learning.json") << json{{"seed", seed}, {"sequence", seq}}.dump() << "\n";
}

// `situated experiment retrain ARGS` with its output in out/<log>: the exit status and output.
std::pair<int, std::string> retrain(const fs::path& out, const std::string& log, const std::vector<std::string>& args) {
  std::vector<std::string> a{"experiment", "retrain"};
  a.insert(a.end(), args.begin(), args.end());
  auto p = situated::test::start_situated(out, log, a);
  const auto rc = p.wait(300s);
  return {rc.value_or(-1), situated::test::read_file(out / log)};
}

json load(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::vector<std::string> small(const fs::path& from, const fs::path& out, std::vector<std::string> extra = {},
                               const std::string& samples = "60,150") {
  std::vector<std::string> a{"--from", from.string(), "--out", out.string(), "--samples", samples, "--recipe",
                             "improved", "--iterations", "1200", "--max-runs", "1", "--tests", "6",
                             // consecutive windows: a fraction of stride 2's cost (ASan)
                             "--set", "model_trainer.train.stride=0"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

}  // namespace

TEST(Retrain, ReplaysTable1OnRecordedSequencesDeterministically) {
  const fs::path out = situated::test::out_dir("retrain");
  write_run(out / "sweep" / "seed-1", 1, 400);
  write_run(out / "sweep" / "seed-2", 2, 400);
  const auto [rc, text] = retrain(out, "a.log", small(out / "sweep", out / "a"));
  ASSERT_EQ(rc, 0) << text;
  const json a = load(out / "a" / "retrain.json");
  ASSERT_EQ(a["runs"].size(), 2u);
  for (const json& r : a["runs"]) {
    ASSERT_EQ(r["trials"].size(), 2u);
    EXPECT_EQ(r["trials"][0]["samples"], 60);
    EXPECT_EQ(r["trials"][1]["samples"], 150);
    for (const json& t : r["trials"]) {
      EXPECT_EQ(t["tests"], 6);
      EXPECT_GT(t["situated_tests"].get<int>(), 0);
      // the first travel starts right after the training samples
      EXPECT_EQ(t["test_travels"][0]["start"], t["samples"]);
    }
    // this environment is learnable: at 150 samples the lookahead beats predicting the mean
    const json& last = r["trials"][1];
    EXPECT_LT(last["mspe"].get<double>(), last["mspe_mean_baseline"].get<double>() / 2) << r["name"];
  }
  const std::string md = situated::test::read_file(out / "a" / "summary.md");
  EXPECT_NE(md.find("| 150 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 60 |"), std::string::npos) << md;
  EXPECT_GT(fs::file_size(out / "a" / "retrain.png"), 1000u) << text;
  EXPECT_NE(md.find("over 2 recorded sequences"), std::string::npos) << md;

  // The same call again (one sequence, one size) gives the same numbers.
  const auto [rc2, text2] = retrain(out, "b.log", small(out / "sweep" / "seed-2", out / "b", {"--no-plot"}, "150"));
  ASSERT_EQ(rc2, 0) << text2;
  const json b = load(out / "b" / "retrain.json");
  EXPECT_EQ(a["runs"][1]["trials"][1]["mspe"], b["runs"][0]["trials"][0]["mspe"]);
  EXPECT_EQ(a["runs"][1]["trials"][1]["avg_steps_to_situate"], b["runs"][0]["trials"][0]["avg_steps_to_situate"]);

  // An ensemble of two: two members, each trained from its own seed.
  const auto [rc3, text3] =
      retrain(out, "c.log", small(out / "sweep" / "seed-1", out / "c", {"--ensemble", "2", "--no-plot"}, "60"));
  ASSERT_EQ(rc3, 0) << text3;
  const json c = load(out / "c" / "retrain.json");
  const json& members = c["runs"][0]["trials"][0]["members"];
  ASSERT_EQ(members.size(), 2u);
  EXPECT_NE(members[0]["train_seed"], members[1]["train_seed"]);
  EXPECT_NE(situated::test::read_file(out / "c" / "summary.md").find("ensembles of 2 models"), std::string::npos);
}

TEST(Retrain, BadInputIsRefusedNamingTheFileOrOption) {
  const fs::path out = situated::test::out_dir("retrain-bad");
  write_run(out / "good", 1, 300);
  // A NaN (as JSON has it: a string or null) in one event.
  fs::create_directories(out / "nan");
  json d = load(out / "good" / "learning.json");
  d["sequence"][7]["p"][0] = "NaN";
  std::ofstream(out / "nan" / "learning.json") << d.dump();
  const struct {
    std::vector<std::string> args;
    std::string says;
  } cases[] = {
      {small(out / "missing", out / "o1"), "holds no learning.json"},
      {small(out / "nan", out / "o2"), "sequence[7].p[0]"},
      {small(out / "good", out / "o3", {"--set", "model_trainer.sizes.hiden=3"}), "sizes.hiden"},
      {small(out / "good", out / "o4", {"--set", "world_simulator.seed=3"}), "world_simulator.seed"},
      {small(out / "good", out / "o5", {}, "400"), "too few"},
      {small(out / "good", out / "o6", {"--ensemble", "0"}), "--ensemble"},
  };
  for (const auto& c : cases) {
    const auto [rc, log] = retrain(out, "bad.log", c.args);
    EXPECT_NE(rc, 0) << log;
    EXPECT_NE(log.find(c.says), std::string::npos) << "expected '" << c.says << "' in:\n" << log;
  }
}
