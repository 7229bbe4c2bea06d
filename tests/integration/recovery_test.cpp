// situated experiment recovery end to end over loopback DDS: a small t-maze learning run, then
// two disturbances; recovery.json is consistent (an obstacle goes down after the 2nd stop and
// away at the 4th; a loss comes after the placement; a recovery after the removal and the loss).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

TEST(Recovery, DisturbancesAreConsistent) {
  const fs::path out = situated::test::out_dir("recovery");
  auto p = situated::test::start_situated(out, "recovery.log",
                                          {"experiment", "recovery", "--workspace", "t-maze", "--seed", "1", "--trials",
                                           "102", "--tests", "1", "--iterations", "4000", "--max-runs", "1",
                                           "--disturbances", "2", "--domain", "67", "--out",
                                           (out / "run").string(), "--no-figures"});
  const auto rc = p.wait(600s);  // a sanitizer build trains slowly
  const std::string log = situated::test::read_file(out / "recovery.log");
  ASSERT_TRUE(rc.has_value()) << log;
  ASSERT_EQ(*rc, 0) << log;
  std::ifstream in(out / "run" / "recovery.json");
  ASSERT_TRUE(in) << log;
  const json r = json::parse(in);
  ASSERT_EQ(r["disturbances"].size(), 2u);
  EXPECT_EQ(r["summary"]["disturbances"], 2);
  int placed = 0, lost = 0;
  for (const json& d : r["disturbances"]) {
    if (!d["placed"].get<bool>()) continue;
    ++placed;
    lost += d["lost"].get<bool>() ? 1 : 0;
    const int first = d["situated_at"], place = d["placed_after"], remove = d["removed_at"];
    EXPECT_EQ(place, first + 1);   // the 2nd stop
    EXPECT_EQ(remove, first + 3);  // the 4th
    ASSERT_FALSE(d["steps"].empty());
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
      }
    }
  }
  EXPECT_GE(placed, 1) << log;
  EXPECT_EQ(r["summary"]["placed"], placed);
  // A disc on the route ahead makes the inputs unexpected: what the test is about.
  EXPECT_GE(lost, 1) << "no disturbance made the robot lose its situation";
  EXPECT_EQ(r["summary"]["lost"], lost);
}
