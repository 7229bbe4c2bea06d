// situated experiment recovery end to end over loopback DDS: a small t-maze learning run, then
// two disturbances; recovery.json is consistent (an obstacle goes down after the 2nd stop and
// away at the 4th; a loss comes after the placement; a recovery after the removal and the loss)
// and the same in a second run of the seed.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "situated/launch/process.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

// One small run of the experiment (t-maze, 2 disturbances) on its own domain.
situated::launch::Process start_run(const fs::path& out, const std::string& name, const std::string& domain) {
  return situated::test::start_situated(out, name + ".log",
                                        {"experiment", "recovery", "--workspace", "t-maze", "--seed", "1", "--trials",
                                         "102", "--tests", "1", "--iterations", "4000", "--max-runs", "1",
                                         "--disturbances", "2", "--domain", domain, "--out", (out / name).string(),
                                         "--no-figures"});
}

json finished_run(situated::launch::Process& p, const fs::path& out, const std::string& name) {
  const auto rc = p.wait(600s);
  const std::string log = situated::test::read_file(out / (name + ".log"));
  EXPECT_TRUE(rc.has_value()) << log;
  EXPECT_EQ(rc.value_or(-1), 0) << log;
  std::ifstream in(out / name / "recovery.json");
  EXPECT_TRUE(in) << log;
  return in ? json::parse(in) : json();
}

}  // namespace

// Two runs of one seed side by side: the robot is held at events while disturbed, so the same
// events, obstacles and predictions however the two share the machine; each run consistent.
TEST(Recovery, DisturbancesAreConsistentAndRepeatFromTheSeed) {
  const fs::path out = situated::test::out_dir("recovery");
  auto p = start_run(out, "run", "67");
  auto again = start_run(out, "again", "76");
  const json r = finished_run(p, out, "run");
  const json r2 = finished_run(again, out, "again");
  ASSERT_FALSE(r.is_null());
  ASSERT_FALSE(r2.is_null());
  EXPECT_EQ(r["disturbances"], r2["disturbances"]);
  const std::string log = situated::test::read_file(out / "run.log");
  ASSERT_EQ(r["disturbances"].size(), 2u);
  EXPECT_EQ(r["summary"]["disturbances"], 2);
  int placed = 0, lost = 0;
  for (const json& d : r["disturbances"]) {
    if (!d["placed"].get<bool>()) continue;
    ++placed;
    lost += d["lost"].get<bool>() ? 1 : 0;
    const int situated = d["situated_at"], place = d["placed_after"], remove = d["removed_at"];
    EXPECT_EQ(place, situated + 2);   // the 2nd event after the situated one
    EXPECT_EQ(remove, situated + 4);  // the 4th
    ASSERT_FALSE(d["steps"].empty());
    EXPECT_EQ(d["steps"][0]["seq"].get<int>(), situated);
    EXPECT_TRUE(d["steps"][0]["situated"].get<bool>());
    for (const json& s : d["steps"]) {
      EXPECT_EQ(s["p"].size(), 5u);
      EXPECT_EQ(s["predicted"].size(), 5u);
      EXPECT_GE(s["max_error"].get<double>(), 0.0);
    }
    if (d["lost"].get<bool>()) {
      EXPECT_GT(d["lost_at"].get<int>(), place);
      if (d["recovered"].get<bool>()) {
        EXPECT_GE(d["recovered_at"].get<int>(), remove);
        EXPECT_GT(d["recovered_at"].get<int>(), d["lost_at"].get<int>());
        EXPECT_EQ(d["steps_to_recover_after_removal"].get<int>(), d["recovered_at"].get<int>() - remove);
        // The prediction is correct again (every unit within the default threshold, 0.15) from
        // correct_again_at up to the situated event, and was not at the event before it.
        const int correct = d["correct_again_at"], recovered = d["recovered_at"];
        EXPECT_GE(correct, remove);
        EXPECT_LE(correct, recovered);
        EXPECT_EQ(d["steps_to_correct_after_removal"].get<int>(), correct - remove);
        for (const json& s : d["steps"]) {
          const int seq = s["seq"];
          const double err = s["max_error"];
          if (seq >= correct && seq <= recovered) {
            EXPECT_LT(err, 0.15) << "event " << seq;
          }
          if (seq == correct - 1 && seq >= remove) {
            EXPECT_GE(err, 0.15) << "event " << seq;
          }
        }
      }
    }
  }
  EXPECT_GE(placed, 1) << log;
  EXPECT_EQ(r["summary"]["placed"], placed);
  // A disc on the route ahead makes the inputs unexpected: what the test is about.
  EXPECT_GE(lost, 1) << "no disturbance made the robot lose its situation";
  EXPECT_EQ(r["summary"]["lost"], lost);
}
