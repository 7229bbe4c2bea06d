// situated up: the whole system comes up supervised, runs its scenario, serves a goal, restarts
// a service that dies, and on SIGTERM stops with no process left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using situated::test::out_dir;
using situated::test::read_file;
using situated::test::start_situated;
using situated::test::wait_for;

namespace {
constexpr int kDomain = 50;  // this test's own DDS domain

json services_of(const fs::path& dir) {
  const std::string text = read_file(dir / "services.json");
  json j = json::parse(text, nullptr, false);
  return j.is_discarded() ? json() : j;
}

int pid_of(const json& j, const std::string& name) {
  if (!j.is_object()) return -1;
  for (const json& m : j["services"])
    if (m["name"] == name) return m["pid"].get<int>();
  return -1;
}

// Processes (other than `up` itself) whose environment says `up` started them.
std::vector<int> children_of(int launcher) {
  std::vector<int> out;
  const std::string tag = "SITUATED_PARENT_PID=" + std::to_string(launcher);
  for (const auto& d : fs::directory_iterator("/proc")) {
    const std::string name = d.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(d.path() / "environ", std::ios::binary);
    const std::string env{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    for (size_t at = 0; at < env.size();) {
      const size_t end = env.find('\0', at);
      if (env.compare(at, (end == std::string::npos ? env.size() : end) - at, tag) == 0) out.push_back(std::stoi(name));
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return out;
}
}  // namespace

TEST(Up, ScenarioServeRestartAndCleanStop) {
  const fs::path out = out_dir("up");
  const fs::path run = out / "run";
  auto up = start_situated(out, "up.log",
                           {"up", "--workspace", "t-maze", "--trials", "49", "--tests", "1", "--goals", "1", "--serve",
                            "-1", "--domain", std::to_string(kDomain), "--run-dir", run.string(), "--restart-backoff",
                            "0.2", "--hang-after", "5", "--status-every", "0", "--view", "0",
                            // supervision is under test, not the model: a short run keeps the ASan
                            // build, loaded by parallel tests, well inside the wait below
                            "--set", "model_trainer.train.iterations=3000"});
  const auto log = [&] { return read_file(out / "up.log"); };
  ASSERT_TRUE(wait_for([&] { return log().find("up: serving goals") != std::string::npos || !up.running(); }, 300s))
      << log();
  ASSERT_TRUE(up.running()) << log();
  const std::string text = log();
  EXPECT_NE(text.find("up: all 7 services ready"), std::string::npos) << text;
  EXPECT_NE(text.find("trial 1: 49 samples"), std::string::npos) << text;
  EXPECT_NE(text.find("goals 1, success rate"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(run / "planning.json"));
  EXPECT_TRUE(fs::exists(run / "logs" / "model_trainer.log"));
  ASSERT_TRUE(fs::exists(run / "sequence.json"));

  // --view: the live view runs once the services do, and serves its page.
  EXPECT_NE(text.find("up: live view started"), std::string::npos) << text;
  std::smatch found;
  std::string view_log;
  ASSERT_TRUE(wait_for([&] {
    view_log = read_file(run / "logs" / "view.log");
    return std::regex_search(view_log, found, std::regex("ws://127\\.0\\.0\\.1:([0-9]+)/"));
  }, 20s)) << view_log;
  const uint16_t view_port = static_cast<uint16_t>(std::stoi(found[1]));
  const std::string page = situated::test::http_exchange(view_port, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_NE(page.find("HTTP/1.1 200"), std::string::npos) << page;
  const std::string map = situated::test::http_exchange(view_port, "GET /map.json HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_NE(map.find("HTTP/1.1 200"), std::string::npos) << map.substr(0, 200);

  // A service that dies is started again.
  const json before = services_of(run);
  const int situator = pid_of(before, "situator");
  ASSERT_GT(situator, 0) << before.dump();
  ASSERT_EQ(kill(situator, SIGKILL), 0);
  ASSERT_TRUE(wait_for([&] { return log().find("situator restarted") != std::string::npos; }, 30s)) << log();
  ASSERT_TRUE(wait_for([&] { const int p = pid_of(services_of(run), "situator"); return p > 0 && p != situator; }, 10s));

  // A service that hangs (stopped: its heartbeat falls silent) is killed and started again. The
  // trainer restarted receives the scenario's request again and knows it answered it.
  const int trainer = pid_of(services_of(run), "model_trainer");
  ASSERT_GT(trainer, 0);
  ASSERT_EQ(kill(trainer, SIGSTOP), 0);
  ASSERT_TRUE(wait_for([&] { return log().find("model_trainer hung (no heartbeat for") != std::string::npos; }, 60s))
      << log();
  ASSERT_TRUE(wait_for([&] { return log().find("model_trainer restarted") != std::string::npos; }, 30s)) << log();
  ASSERT_TRUE(wait_for([&] { const int p = pid_of(services_of(run), "model_trainer"); return p > 0 && p != trainer; }, 10s));
  EXPECT_TRUE(wait_for([&] {
    return read_file(run / "logs" / "model_trainer.log").find("train request 1: 49 samples") != std::string::npos &&
           read_file(run / "logs" / "model_trainer.log").find("answered already") != std::string::npos;
  }, 30s)) << read_file(run / "logs" / "model_trainer.log");

  // It keeps serving goals: one of the robot's own events as a goal gets a plan.
  const json seq = json::parse(read_file(run / "sequence.json"));
  ASSERT_FALSE(seq["sequence"].empty());
  const std::string event = std::to_string(seq["sequence"][seq["sequence"].size() / 2]["seq"].get<int>());
  auto goal = start_situated(out, "goal.log", {"goal", "--domain", std::to_string(kDomain), "--event", event,
                                               "--sequence", (run / "sequence.json").string()});
  EXPECT_EQ(goal.wait(60s).value_or(-1), 0) << read_file(out / "goal.log");
  EXPECT_TRUE(wait_for([&] { return log().find("up: plan ") != std::string::npos; }, 120s)) << log();

  // The sequence records each event's true pose, so a place the robot met is a goal as a point
  // of the workspace: p_d is the mean input at that node, which the event's own input is within
  // the spread of.
  int posed = 0;
  const json* chosen = nullptr;
  for (const json& e : seq["sequence"])
    if (!e["pose"].is_null()) {
      ++posed;
      if (chosen == nullptr && e["seq"].get<size_t>() >= seq["sequence"].size() / 2) chosen = &e;
    }
  EXPECT_GE(posed, static_cast<int>(seq["sequence"].size() * 9 / 10));
  ASSERT_NE(chosen, nullptr);
  const json& pose = (*chosen)["pose"];
  const std::string point = std::to_string(pose["x"].get<double>()) + "," + std::to_string(pose["y"].get<double>()) + "," +
                            std::to_string(pose["yaw"].get<double>());
  auto at_point = start_situated(out, "goal_point.log", {"goal", "--point", point, "--sequence",
                                                        (run / "sequence.json").string(), "--dry-run"});
  // it probes the true graph of t-maze first: about 1 s in the release build, over a minute in
  // the sanitizer build beside another test
  ASSERT_EQ(at_point.wait(240s).value_or(-1), 0) << read_file(out / "goal_point.log");
  const std::string said = read_file(out / "goal_point.log");
  const size_t spread_at = said.find("spread ");
  const size_t p_at = said.find("p_d ");
  ASSERT_NE(spread_at, std::string::npos) << said;
  ASSERT_NE(p_at, std::string::npos) << said;
  const double spread = std::stod(said.substr(spread_at + 7));
  std::stringstream values(said.substr(p_at + 4));
  std::vector<double> pd;
  for (std::string v; std::getline(values, v, ',');) pd.push_back(std::stod(v));
  ASSERT_EQ(pd.size(), (*chosen)["p"].size()) << said;
  for (size_t i = 0; i < pd.size(); ++i) EXPECT_LE(std::abs(pd[i] - (*chosen)["p"][i].get<double>()), spread + 1e-3) << said;
  // The run keeps the true graph it judged its goals on: with it, the same point needs no probe.
  ASSERT_TRUE(fs::exists(run / "graph.json"));
  auto on_graph = start_situated(out, "goal_graph.log", {"goal", "--point", point, "--sequence", (run / "sequence.json").string(),
                                                        "--graph", (run / "graph.json").string(), "--dry-run"});
  ASSERT_EQ(on_graph.wait(60s).value_or(-1), 0) << read_file(out / "goal_graph.log");
  const std::string said_on_graph = read_file(out / "goal_graph.log");
  EXPECT_EQ(said_on_graph.find("probing"), std::string::npos) << said_on_graph;
  EXPECT_EQ(said_on_graph.substr(said_on_graph.find("goal (")), said.substr(said.find("goal ("))) << said_on_graph;

  // A click on the view's map: the same point as a goal, published by the view, gets a plan.
  const auto plans = [&] {
    size_t n = 0;
    for (size_t at = log().find("up: plan "); at != std::string::npos; at = log().find("up: plan ", at + 1)) ++n;
    return n;
  };
  const size_t plans_before = plans();
  const std::string query = "x=" + std::to_string(pose["x"].get<double>()) + "&y=" + std::to_string(pose["y"].get<double>()) +
                            "&yaw=" + std::to_string(pose["yaw"].get<double>());
  const std::string clicked = situated::test::http_exchange(
      view_port, "POST /goal?" + query + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  ASSERT_NE(clicked.find("HTTP/1.1 200"), std::string::npos) << clicked;
  const json answer = json::parse(clicked.substr(clicked.find("\r\n\r\n") + 4));
  EXPECT_GE(answer.at("node").get<int>(), 0) << answer.dump();
  EXPECT_TRUE(wait_for([&] { return plans() > plans_before; }, 120s)) << log();
  const std::string refused = situated::test::http_exchange(
      view_port, "POST /goal?x=1 HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  EXPECT_NE(refused.find("HTTP/1.1 400"), std::string::npos) << refused;

  // Foxglove's client on the view publishes a goal (an event's image) and sees its plan.
  {
    const json& event_p = seq["sequence"][seq["sequence"].size() / 3]["p"];
    const json fox_goal{{"id", 424242}, {"active", true}, {"p", event_p}, {"source", "foxglove"}, {"context", json::array()}};
    const fs::path script = fs::path(SITUATED_SOURCE_DIR) / "tools" / "view-check" / "check.js";
    situated::launch::Process fox(situated::launch::ProcessSpec{
        "fox", "/usr/bin/env",
        {"node", script.string(), "ws://127.0.0.1:" + std::to_string(view_port) + "/", "--topics", "/plan", "--count", "1",
         "--goal", fox_goal.dump(), "--goal-topic", "/goal", "--goal-repeat", "1", "--wait-for", "/plan:goal_id=424242",
         "--timeout", "120"},
        (out / "fox.json").string(), {}});
    ASSERT_EQ(fox.wait(150s).value_or(-1), 0) << read_file(out / "fox.json");
    const json f = json::parse(read_file(out / "fox.json"));
    EXPECT_TRUE(f.at("statuses").empty()) << f.dump();
    EXPECT_TRUE(std::any_of(f.at("received").at("/plan").begin(), f.at("received").at("/plan").end(),
                            [](const json& p) { return p.at("goal_id") == 424242; }));
  }

  // SIGTERM: everything stops, in order, and nothing it started is left.
  const int launcher = up.pid();
  EXPECT_FALSE(children_of(launcher).empty());  // the check below can see them while they run
  ASSERT_EQ(kill(launcher, SIGTERM), 0);
  const auto code = up.wait(60s);
  ASSERT_TRUE(code.has_value()) << log();
  EXPECT_EQ(*code, 0) << log();
  EXPECT_NE(log().find("up: every service stopped"), std::string::npos) << log();
  EXPECT_TRUE(children_of(launcher).empty());
  const json last = services_of(run);  // kept: a range-for over a temporary's member would dangle
  for (const json& m : last["services"]) {
    const int pid = m["pid"].get<int>();
    if (pid > 0) {
      EXPECT_NE(kill(pid, 0), 0) << m["name"] << " still runs";
    }
  }
}

// The domain rule (domain 54): a reader on the domain (`situated echo`) does not keep `situated
// up` off it; a running service does, and `situated scenario` waits for all seven services.
TEST(Up, ReadersDoNotBlockTheDomainServicesDo) {
  const fs::path out = out_dir("up_domain");
  auto echo = start_situated(out, "echo.log", {"echo", "/plan", "--domain", "54", "--timeout", "120"});
  // It is on the domain before up looks.
  ASSERT_TRUE(wait_for([&] { return read_file(out / "echo.log").find("listening on /plan") != std::string::npos; }, 30s))
      << read_file(out / "echo.log");
  {
    auto up = start_situated(out, "up_reader.log",
                             {"up", "--workspace", "t-maze", "--domain", "54", "--run-dir", (out / "run").string(),
                              "--status-every", "0"});
    const auto log = [&] { return read_file(out / "up_reader.log"); };
    // past the domain check: it says where it runs (then it probes the map and starts the services)
    ASSERT_TRUE(wait_for([&] { return log().find("up: run directory") != std::string::npos || !up.running(); }, 60s)) << log();
    EXPECT_TRUE(up.running()) << log();
    EXPECT_EQ(log().find("in use"), std::string::npos) << log();
    // SIGTERM: it stops at its next look at the services (after the probe, over a minute under ASan)
    EXPECT_EQ(up.stop(std::chrono::milliseconds(240000)), 0) << log();
  }
  ASSERT_TRUE(echo.running()) << read_file(out / "echo.log");

  auto driver = situated::test::start_service("sensor_driver", out, {"--domain", "54"});
  ASSERT_TRUE(wait_for([&] { return read_file(out / "sensor_driver.log").find("ready") != std::string::npos; }, 30s));
  auto up = start_situated(out, "up_service.log", {"up", "--workspace", "t-maze", "--domain", "54", "--run-dir",
                                                   (out / "run2").string()});
  EXPECT_EQ(up.wait(60s).value_or(-1), 1) << read_file(out / "up_service.log");
  EXPECT_NE(read_file(out / "up_service.log").find("DDS domain 54 is in use"), std::string::npos)
      << read_file(out / "up_service.log");
  EXPECT_FALSE(fs::exists(out / "run2" / "logs")) << "no service was started";

  auto scenario = start_situated(out, "scenario.log", {"scenario", "--workspace", "t-maze", "--domain", "54", "--wait", "3",
                                                       "--run-dir", (out / "scenario").string()});
  EXPECT_EQ(scenario.wait(60s).value_or(-1), 1) << read_file(out / "scenario.log");
  const std::string said = read_file(out / "scenario.log");
  EXPECT_NE(said.find("not on domain 54 after 3 s: world_simulator, branch_detector, kohonen_encoder, "
                      "model_trainer, situator, chaotic_planner"),
            std::string::npos)
      << said;
  echo.stop();
}

// `situated scenario` drives services started by hand with the parameters `situated up` gives
// them (`up --print-services`), the way `up` drives its own (domain 55): the same trials and
// goals, results printed and written; it starts and stops no service.
TEST(Scenario, DrivesServicesStartedByHand) {
  const fs::path out = out_dir("scenario_by_hand");
  const std::vector<std::string> robot{"--workspace", "t-maze", "--trials", "49", "--set", "model_trainer.train.iterations=3000"};
  std::vector<std::string> print{"up", "--print-services", "--run-dir", (out / "hand").string()};
  print.insert(print.end(), robot.begin(), robot.end());
  auto printer = start_situated(out, "services.txt", print);
  ASSERT_EQ(printer.wait(30s).value_or(-1), 0) << read_file(out / "services.txt");
  std::vector<situated::launch::Process> services;
  std::stringstream lines(read_file(out / "services.txt"));
  for (std::string line; std::getline(lines, line);) {
    std::stringstream words(line);
    std::string name, w;
    words >> name;
    std::vector<std::string> args{"--domain", "55", "--lockstep"};
    while (words >> w) args.push_back(w == "\"\"" ? "" : w);
    services.push_back(situated::test::start_service(name, out, args));
  }
  ASSERT_EQ(services.size(), 7u) << read_file(out / "services.txt");

  std::vector<std::string> args{"scenario", "--domain", "55", "--tests", "1", "--goals", "1", "--serve", "0", "--run-dir",
                                (out / "run").string(), "--status-every", "0"};
  args.insert(args.end(), robot.begin(), robot.end());
  auto scenario = start_situated(out, "scenario.log", args);
  const auto log = [&] { return read_file(out / "scenario.log"); };
  ASSERT_EQ(scenario.wait(300s).value_or(-1), 0) << log();
  const std::string text = log();
  EXPECT_NE(text.find("scenario: all 7 services ready"), std::string::npos) << text;
  EXPECT_NE(text.find("the services run on the lock-step clock"), std::string::npos) << text;
  EXPECT_NE(text.find("trial 1: 49 samples"), std::string::npos) << text;
  EXPECT_NE(text.find("goals 1, success rate"), std::string::npos) << text;
  EXPECT_NE(text.find("scenario: done; the services go on"), std::string::npos) << text;
  for (const char* f : {"planning.json", "sequence.json", "graph.json"}) EXPECT_TRUE(fs::exists(out / "run" / f)) << f;
  EXPECT_FALSE(fs::exists(out / "run" / "logs")) << "the scenario starts no service";
  for (situated::launch::Process& s : services) EXPECT_TRUE(s.running()) << s.name() << " ended with the scenario";
  // The state is the services': the trainer kept the scenario's samples in its own state_dir.
  EXPECT_TRUE(fs::exists(out / "hand" / "state" / "trainer" / "dataset.rec"));

  // --once: a run directory with results: printed, then only goals are served.
  auto again = start_situated(out, "again.log", {"scenario", "--domain", "55", "--workspace", "t-maze", "--once", "--serve",
                                                 "1", "--run-dir", (out / "run").string()});
  EXPECT_EQ(again.wait(60s).value_or(-1), 0) << read_file(out / "again.log");
  EXPECT_NE(read_file(out / "again.log").find("scenario: earlier run: goals 1, success rate"), std::string::npos)
      << read_file(out / "again.log");
  EXPECT_EQ(read_file(out / "again.log").find("learn: seed"), std::string::npos) << read_file(out / "again.log");

  // A scenario for another workspace than the simulator's is refused, naming the option.
  auto wrong = start_situated(out, "wrong.log", {"scenario", "--domain", "55", "--workspace", "paper-room", "--run-dir",
                                                 (out / "wrong").string()});
  EXPECT_EQ(wrong.wait(60s).value_or(-1), 1) << read_file(out / "wrong.log");
  EXPECT_NE(read_file(out / "wrong.log").find("--workspace: paper-room, but the world simulator on domain 55 runs t-maze"),
            std::string::npos)
      << read_file(out / "wrong.log");
  for (auto it = services.rbegin(); it != services.rend(); ++it) EXPECT_EQ(it->stop(), 0) << it->name();
}

// --paper-literal gives every service the paper's literal reading (docs/DEFAULTS.md): the
// paper's training of its 12 / 4 net, no near-tie rule, no recovery, every new maximum a
// branch, the paper's planner; a later --set wins, and --recipe together with it is refused.
// Without it the trainer gets the improved recipe and its 20 / 6 net.
TEST(Up, PaperLiteralGivesTheServicesThePapersReading) {
  const fs::path out = out_dir("paper_literal");
  const auto services = [&](const std::string& log, std::vector<std::string> extra) {
    std::vector<std::string> args{"up", "--print-services", "--workspace", "t-maze", "--run-dir", (out / "run").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto printer = start_situated(out, log, args);
    EXPECT_EQ(printer.wait(30s).value_or(-1), 0) << read_file(out / log);
    std::map<std::string, std::string> line;
    std::stringstream lines(read_file(out / log));
    for (std::string l; std::getline(lines, l);) line[l.substr(0, l.find(' '))] = l + ' ';
    return line;
  };
  auto plain = services("plain.txt", {});
  for (const char* flag : {"--train.adam true ", "--sizes.hidden 20 ", "--sizes.c 6 ", "--train.weight_decay 0.03 "})
    EXPECT_NE(plain["model_trainer"].find(flag), std::string::npos) << flag << ' ' << plain["model_trainer"];
  EXPECT_EQ(plain["sensor_driver"].find("--profile.tie_margin"), std::string::npos) << plain["sensor_driver"];

  auto literal = services("literal.txt", {"--paper-literal", "--set", "chaotic_planner.monitor=true"});
  EXPECT_NE(literal["model_trainer"].find("--train.mode closed_loop_free_c0 "), std::string::npos) << literal["model_trainer"];
  for (const char* flag : {"--train.adam", "--sizes.hidden", "--sizes.c", "--train.weight_decay"})
    EXPECT_EQ(literal["model_trainer"].find(flag), std::string::npos) << flag << ' ' << literal["model_trainer"];
  EXPECT_NE(literal["sensor_driver"].find("--profile.tie_margin 0 "), std::string::npos) << literal["sensor_driver"];
  for (const char* flag : {"--contact_distance 0 ", "--stall_fraction 0 ", "--opening_gap 0 "})
    EXPECT_NE(literal["branch_detector"].find(flag), std::string::npos) << flag << ' ' << literal["branch_detector"];
  for (const char* flag : {"--cost.tau_rule full ", "--cost.motor_input raw ", "--csd.past_tau none ", "--replan false ",
                           "--cost.goal_context_weight 0 ", "--csd.iterations 2500 ", "--max_replans 3 ", "--monitor true "})
    EXPECT_NE(literal["chaotic_planner"].find(flag), std::string::npos) << flag << ' ' << literal["chaotic_planner"];
  EXPECT_EQ(literal["chaotic_planner"].find("--monitor false"), std::string::npos) << literal["chaotic_planner"];

  auto both = start_situated(out, "both.txt", {"up", "--print-services", "--workspace", "t-maze", "--paper-literal", "--recipe",
                                               "improved", "--run-dir", (out / "run").string()});
  EXPECT_NE(both.wait(30s).value_or(0), 0);
  EXPECT_NE(read_file(out / "both.txt").find("--recipe excludes --paper-literal"), std::string::npos) << read_file(out / "both.txt");
}
