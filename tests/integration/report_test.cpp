// situated report end to end on a small t-maze run (every experiment once, tiny sizes, DDS
// domain 68): report.md has every section of the paper's results with its figure copied beside
// it, its numbers are those of the runs' result files, a second call collects instead of running,
// and a step whose result is missing is run again on its own (resume).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> report_args(const fs::path& out, std::vector<std::string> extra = {}, const std::string& runs = "runs") {
  std::vector<std::string> a{"report", "--workspace", "t-maze", "--out", (out / "report").string(), "--runs",
                             (out / runs).string(), "--learn-seeds", "1..1", "--plan-seeds", "1..1",
                             "--recovery-seeds", "1..1", "--attractor-seeds", "1..1", "--trials", "49",
                             "--tests", "2", "--iterations", "1500", "--max-runs", "1", "--pairs", "1",
                             "--disturbances", "1", "--d2-iterations", "800", "--attractor-steps", "300",
                             "--planners", "csd,sd", "--domain", "68"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Runs `situated report` with report_args(out, extra), its output in out/<log>; the output,
// after checking that it exited 0 within `timeout`.
std::string run_report(const fs::path& out, const std::string& log, std::chrono::seconds timeout,
                       std::vector<std::string> extra = {}, const std::string& runs = "runs") {
  auto p = situated::test::start_situated(out, log, report_args(out, std::move(extra), runs));
  const auto rc = p.wait(timeout);
  const std::string text = situated::test::read_file(out / log);
  if (!rc || *rc != 0)
    ADD_FAILURE() << (rc ? "exit " + std::to_string(*rc) : "no exit within " + std::to_string(timeout.count()) + " s") << "\n"
                  << text << "\nthe newest service logs:\n" << situated::test::log_tails(out / runs);
  return text;
}

json load(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

}  // namespace

TEST(Report, RunsEveryExperimentCollectsAndResumes) {
  const fs::path out = situated::test::out_dir("report");
  run_report(out, "first.log", 900s);  // a sanitizer build learns slowly
  ASSERT_FALSE(testing::Test::HasFailure());
  const std::string md = situated::test::read_file(out / "report" / "report.md");
  for (const char* section : {"## Fig. 3", "## Table 1", "## Figs. 6 and 7", "## Fig. 8", "## Fig. 10", "## Fig. 11",
                              "## Figs. 12 and 13", "## Fig. 15", "## Summary"})
    EXPECT_NE(md.find(section), std::string::npos) << section << "\n" << md;
  EXPECT_EQ(md.find("Not run yet"), std::string::npos) << md;

  // Every figure linked is there, and the figures of all those results are linked.
  std::set<std::string> linked;
  const std::regex link(R"(\]\(figures/([^)]+)\))");
  for (auto it = std::sregex_iterator(md.begin(), md.end(), link); it != std::sregex_iterator(); ++it) linked.insert((*it)[1]);
  for (const std::string& f : linked) EXPECT_TRUE(fs::exists(out / "report" / "figures" / f)) << f;
  for (const char* f : {"fig3_trajectory.png", "table1.png", "fig6_error_histogram.png", "fig7b_lookahead.png",
                        "fig8_recovery.png", "fig10_csd.png", "fig11_programs.png", "fig12_d2.png", "fig13_hist.png",
                        "fig15_attractor.png"})
    EXPECT_EQ(linked.count(f), 1u) << f;

  // The numbers are the runs': the final trial's median MSPE of each sweep, the d2 study's counts.
  for (const char* recipe : {"paper", "improved"}) {
    const json s = load(out / "runs" / (std::string("learn-") + recipe) / "summary.json");
    char mspe[32];
    std::snprintf(mspe, sizeof mspe, "%.4f", s["table"].back()["mspe"]["median"].get<double>());
    EXPECT_NE(md.find(std::string("(") + recipe + " recipe): MSPE, steps to situate | 0.009, 5.2 | " + mspe), std::string::npos)
        << recipe << " " << mspe << "\n" << md;
    // Every Table 1 says how many test travels never situated (MSPE is over the others).
    const json& never = s["table"].back()["never_situated"];
    ASSERT_TRUE(never.contains("tests") && never.contains("of")) << s.dump();
    EXPECT_GT(never["of"].get<int>(), 0);
    EXPECT_LE(never["tests"].get<int>(), never["of"].get<int>());
    const std::string cell = " | " + std::to_string(never["tests"].get<int>()) + " of " + std::to_string(never["of"].get<int>()) + " | ";
    EXPECT_NE(md.find(cell), std::string::npos) << cell << "\n" << md;
  }
  const json csd = load(out / "runs" / "csd" / "seed-1" / "csd.json");
  for (const json& r : csd["d2_study"]["runs"]) {
    char row[32];
    std::snprintf(row, sizeof row, "| %.1f | %d |", r["d2"].get<double>(), r["distinct"].get<int>());
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
  // The summary's verdicts follow the runs: Fig. 8 is met only when every lost disturbance was
  // regained, the prediction correct again within 4 events (median) of the removal, the paper's
  // 2 and a few; Fig. 15 gives the
  // share of orbit steps predicting an input the robot really meets.
  {
    const json rec = load(out / "runs" / "recovery" / "seed-1" / "recovery.json");
    int lost = 0, recovered = 0;
    std::vector<double> after;
    for (const json& d : rec["disturbances"]) {
      if (!d.value("placed", false)) continue;
      lost += d.value("lost", false) ? 1 : 0;
      if (d.value("recovered", false)) {
        ++recovered;
        after.push_back(d["steps_to_correct_after_removal"].get<double>());
      }
    }
    std::sort(after.begin(), after.end());
    const double med = after.empty() ? 1e9
                       : after.size() % 2 ? after[after.size() / 2]
                                          : 0.5 * (after[after.size() / 2 - 1] + after[after.size() / 2]);
    const std::string verdict = lost > 0 && recovered == lost && med <= 4.0 ? "met" : recovered > 0 ? "partly" : "not met";
    const size_t row = md.find("| Fig. 8: prediction correct again within 4 events");
    ASSERT_NE(row, std::string::npos) << md;
    const std::string line = md.substr(row, md.find('\n', row) - row);
    EXPECT_NE(line.find("| " + verdict + " |"), std::string::npos) << line << " (median " << med << ", " << recovered << " of " << lost << ")";
    const json att = load(out / "runs" / "attractor" / "seed-1" / "attractor.json");
    char share[32];
    std::snprintf(share, sizeof share, "%.3f", att["comparison"]["share_orbit_steps_near_true_p"].get<double>());
    EXPECT_NE(md.find(std::string("orbit steps predicting an input the robot meets ") + share), std::string::npos) << share << "\n" << md;
  }
  const json plan = load(out / "runs" / "plan-csd" / "seed-1" / "planning.json");
  char rate[16];
  std::snprintf(rate, sizeof rate, "%.2f", plan["success_rate"].get<double>());
  EXPECT_NE(md.find(std::string("| chaotic steepest descent, the default: 40,000 iterations, plan monitoring, the goal's context (beyond the paper) | 1 | ") + rate + " |"), std::string::npos) << md;
  // The judge: no ratio below 1; a route with a step off the true graph has no ratio and is
  // counted apart; the report's row gives both counts.
  ASSERT_TRUE(plan.contains("optimality_ratios_below_one") && plan.contains("routes_off_graph")) << plan.dump();
  EXPECT_EQ(plan["optimality_ratios_below_one"].get<int>(), 0);
  int off_graph = 0;
  for (const json& p : plan["pairs"]) {
    if (p.contains("optimality_ratio")) {
      EXPECT_GE(p["optimality_ratio"].get<double>(), 1.0 - 1e-9) << p.dump();
      EXPECT_EQ(p["route_off_graph_steps"].get<int>(), 0) << p.dump();
    }
    const bool judged = p.contains("shortest_length_m") && p["shortest_length_m"].get<double>() > 0;
    if (judged && p["success"].get<bool>() && p["route_off_graph_steps"].get<int>() > 0) {
      EXPECT_FALSE(p.contains("optimality_ratio")) << p.dump();
      ++off_graph;
    }
  }
  EXPECT_EQ(plan["routes_off_graph"].get<int>(), off_graph);
  {
    const size_t row = md.find("| chaotic steepest descent, the default: 40,000 iterations, plan monitoring, the goal's context (beyond the paper) | 1 | ");
    ASSERT_NE(row, std::string::npos);
    const std::string line = md.substr(row, md.find('\n', row) - row);
    const std::string cell = " | " + std::to_string(plan["optimality_ratios_below_one"].get<int>()) + " / " +
                             std::to_string(plan["routes_off_graph"].get<int>()) + " | ";
    EXPECT_NE(line.find(cell), std::string::npos) << cell << "\n" << line;
  }

  // Each miss of the planning run is classified by the plan's own predictions, consistently.
  std::map<std::string, int> misses;
  for (const json& p : plan["pairs"]) {
    if (!p.contains("program")) continue;  // no plan made: nothing to judge
    ASSERT_EQ(p["predicted_nodes"].size(), p["actual_nodes"].size());
    ASSERT_EQ(p["predicted"].size(), p["actual_nodes"].size());
    size_t agree = 0;
    while (agree < p["actual_nodes"].size() && p["predicted_nodes"][agree] == p["actual_nodes"][agree]) ++agree;
    if (agree < p["actual_nodes"].size()) {
      EXPECT_EQ(p["first_wrong_step"], static_cast<int>(agree));
    } else {
      EXPECT_TRUE(p["first_wrong_step"].is_null());
    }
    if (p["success"].get<bool>()) {
      EXPECT_FALSE(p.contains("miss"));
      continue;
    }
    const std::string why = p["miss"];
    ++misses[why];
    if (why == "model error") {
      EXPECT_FALSE(p["first_wrong_step"].is_null());
    } else if (why == "cost") {
      EXPECT_TRUE(p["first_wrong_step"].is_null());
    }
  }
  for (const auto& [why, count] : plan["misses"].items()) EXPECT_EQ(count.get<int>(), misses[why]) << why;
  // Goals are nodes no other node looks like (no --ambiguous-goals): no miss ends at a lookalike.
  int lookalikes = 0, successes = 0;
  for (const json& p : plan["pairs"]) {
    lookalikes += p.value("arrived_lookalike", false) ? 1 : 0;
    EXPECT_FALSE(p["goal_has_lookalike"].get<bool>()) << p.dump();
    successes += p["success"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(plan["arrived_lookalike"].get<int>(), lookalikes);
  EXPECT_EQ(lookalikes, 0);
  EXPECT_DOUBLE_EQ(plan["success_or_lookalike_rate"].get<double>(),
                   static_cast<double>(successes) / plan["goals"].get<double>());
  // The run's travel with the true pose of its events (for `situated goal --point`).
  const json travel = load(out / "runs" / "plan-csd" / "seed-1" / "sequence.json");
  ASSERT_FALSE(travel["sequence"].empty());
  size_t posed = 0;
  for (const json& e : travel["sequence"]) posed += e["pose"].is_null() ? 0 : 1;
  EXPECT_GE(posed * 10, travel["sequence"].size() * 9) << posed << " of " << travel["sequence"].size();
  EXPECT_TRUE(travel.contains("workspace_path"));

  // A second call collects: nothing runs again.
  const auto recorded = fs::last_write_time(out / "runs" / "wander" / "seed-1" / "report-step.json");
  const std::string second = run_report(out, "second.log", 120s);
  EXPECT_EQ(second.find("situated experiment"), std::string::npos) << second;
  EXPECT_NE(second.find("wander/seed-1: collected"), std::string::npos) << second;
  EXPECT_EQ(fs::last_write_time(out / "runs" / "wander" / "seed-1" / "report-step.json"), recorded);

  // Resume: only the step whose result is gone runs again.
  fs::remove(out / "runs" / "plan-sd" / "seed-1" / "planning.json");
  const std::string third = run_report(out, "third.log", 600s);
  EXPECT_NE(third.find("plan-sd/seed-1: situated experiment plan"), std::string::npos) << third;
  EXPECT_EQ(third.find("plan-csd/seed-1: situated experiment plan"), std::string::npos) << third;
  EXPECT_TRUE(fs::exists(out / "runs" / "plan-sd" / "seed-1" / "planning.json"));

  // --collect-only with a step missing: nothing runs, and the report names the step as not run.
  fs::remove_all(out / "runs" / "attractor");
  const std::string fourth = run_report(out, "fourth.log", 120s, {"--collect-only"});
  EXPECT_EQ(fourth.find("situated experiment"), std::string::npos) << fourth;
  const std::string partial = situated::test::read_file(out / "report" / "report.md");
  EXPECT_NE(partial.find("*Not run yet* (step `attractor/seed-1`)"), std::string::npos) << partial;

  // --set reaches the steps that run that service (the body's entries reach wander too), and a
  // result made without it is named as another command's (here collected: --collect-only).
  const std::string fifth =
      run_report(out, "fifth.log", 120s, {"--collect-only", "--set", "world_simulator.range_finder.period=0.1"});
  EXPECT_EQ(fifth.find(": situated experiment"), std::string::npos) << fifth;  // nothing ran
  for (const char* step : {"wander/seed-1", "learn-improved", "plan-csd/seed-1", "recovery"})
    EXPECT_NE(fifth.find(std::string(step) + ": " + (out / "runs").string()), std::string::npos) << step << "\n" << fifth;
  EXPECT_NE(fifth.find("another command: collected all the same (--collect-only)"), std::string::npos) << fifth;
  EXPECT_EQ(fifth.find("csd/seed-1: " + (out / "runs" / "csd").string()), std::string::npos) << fifth;  // takes no --set
  const std::string with_set = situated::test::read_file(out / "report" / "report.md");
  EXPECT_NE(with_set.find("--set world_simulator.range_finder.period=0.1\n```"), std::string::npos) << with_set;

  // Runs moved to another directory are still the same steps': collected, none another command's.
  fs::rename(out / "runs", out / "moved");
  const std::string sixth = run_report(out, "sixth.log", 120s, {"--collect-only"}, "moved");
  EXPECT_NE(sixth.find("wander/seed-1: collected from " + (out / "moved").string()), std::string::npos) << sixth;
  EXPECT_NE(sixth.find("csd/seed-1: collected from"), std::string::npos) << sixth;
  EXPECT_EQ(sixth.find("another command"), std::string::npos) << sixth;
}

TEST(Report, BadArgumentsAreRefusedBeforeAnythingRuns) {
  const fs::path out = situated::test::out_dir("report-bad");
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"report", "--workspace", "no-such-workspace", "--out", (out / "a").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--learn-seeds", "x..y", "--out", (out / "b").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--trials", "49,1", "--out", (out / "c").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--planners", "csd,nope", "--out", (out / "d").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--planners", "sd", "--out", (out / "e").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--set", "period=0.1", "--out", (out / "f").string()},
        std::vector<std::string>{"report", "--workspace", "t-maze", "--set", "world_simulator.no_such=1", "--out",
                                 (out / "g").string()}}) {
    auto p = situated::test::start_situated(out, "bad.log", bad);
    const auto rc = p.wait(30s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_NE(*rc, 0) << bad[2] << " " << bad[4];
    EXPECT_FALSE(fs::exists(out / "a" / "runs")) << situated::test::read_file(out / "bad.log");
    EXPECT_FALSE(fs::exists(out / "b")) << situated::test::read_file(out / "bad.log");
    EXPECT_FALSE(fs::exists(out / "g")) << situated::test::read_file(out / "bad.log");
  }
}
