// `situated experiment plan` end to end (DDS domains 56 and 57): learning, then goals given while
// the branch detector holds the robot at events (/detector_gate). Two runs of one seed, one after
// the other under different loads of the machine, give the same goals from the same events, the
// same programs and the same routes.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

json plan_run(const fs::path& out, const std::string& name, int domain) {
  const std::vector<std::string> args{"experiment", "plan", "--workspace", "t-maze", "--seed", "3", "--pairs", "3",
                                      "--trials", "49", "--tests", "2", "--iterations", "3000", "--no-figures",
                                      "--domain", std::to_string(domain), "--out", (out / name).string()};
  auto p = situated::test::start_situated(out, name + ".log", args);
  const std::optional<int> rc = p.wait(400s);
  EXPECT_EQ(rc.value_or(-1), 0) << situated::test::read_file(out / (name + ".log"));
  std::ifstream in(out / name / "planning.json");
  return in ? json::parse(in) : json();
}

// What a goal was and what the robot did for it, without the wall times.
json route(const json& pair) {
  json r;
  for (const char* key : {"goal_node", "robot_node_when_given", "planned_at_seq", "program", "visited", "success"})
    r[key] = pair.value(key, json());
  return r;
}

}  // namespace

TEST(PlanExperiment, RepeatsItsGoalsPlansAndRoutesFromTheSeed) {
  const fs::path out = situated::test::out_dir("plan-experiment");
  const json a = plan_run(out, "a", 56);
  const json b = plan_run(out, "b", 57);
  ASSERT_TRUE(a.contains("pairs")) << a.dump();
  ASSERT_TRUE(b.contains("pairs")) << b.dump();
  ASSERT_EQ(a["pairs"].size(), 3u);
  ASSERT_EQ(b["pairs"].size(), a["pairs"].size());
  int planned = 0;
  for (size_t k = 0; k < a["pairs"].size(); ++k) {
    EXPECT_EQ(route(a["pairs"][k]), route(b["pairs"][k])) << "goal " << k + 1;
    planned += a["pairs"][k].contains("program") ? 1 : 0;
  }
  EXPECT_GE(planned, 1) << a.dump();  // at least one goal was planned and walked
  EXPECT_EQ(a["success_rate"], b["success_rate"]);
  EXPECT_EQ(a["inputs"]["events"], b["inputs"]["events"]);
}
