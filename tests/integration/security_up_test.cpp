// The whole system under DDS Security: `situated up --security DIR` learns and plans with every
// service authenticated as its own name and held to its own topics (DDS domain 79).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "support.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST(SecurityUp, TheSystemLearnsAndPlansWithEveryServiceAuthenticated) {
  const fs::path out = situated::test::out_dir("security-up");
  auto init = situated::test::start_situated(out, "init.log", {"security", "init", (out / "sec").string()});
  ASSERT_EQ(init.wait(120s).value_or(-1), 0) << situated::test::read_file(out / "init.log");
  const fs::path run = out / "run";
  auto up = situated::test::start_situated(
      out, "up.log",
      {"up", "--security", (out / "sec").string(), "--workspace", "t-maze", "--trials", "49", "--tests", "1", "--goals", "1",
       "--serve", "0", "--domain", "79", "--run-dir", run.string(), "--status-every", "0", "--view", "0", "--set",
       "model_trainer.train.iterations=3000"});
  const auto rc = up.wait(600s);  // a sanitizer build trains slowly
  const std::string log = situated::test::read_file(out / "up.log");
  ASSERT_TRUE(rc.has_value()) << log;
  ASSERT_EQ(*rc, 0) << log;
  std::ifstream in(run / "planning.json");
  ASSERT_TRUE(in) << log;
  const nlohmann::json planning = nlohmann::json::parse(in);
  EXPECT_EQ(planning["goals"].get<int>(), 1) << planning.dump();
  EXPECT_EQ(planning["pairs"].size(), 1u) << planning.dump();
  for (const char* service : {"world_simulator", "sensor_driver", "branch_detector", "kohonen_encoder", "model_trainer", "situator",
                              "chaotic_planner"}) {
    const std::string slog = situated::test::read_file(run / "logs" / (std::string(service) + ".log"));
    EXPECT_NE(slog.find(std::string("DDS Security as '") + service + "'"), std::string::npos) << service << ":\n" << slog;
    EXPECT_EQ(slog.find("Not Allowed By Security"), std::string::npos) << service << ":\n" << slog;
  }
}
