#include "goal.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "situated/dds/dds.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"

namespace situated::tools {

namespace {
struct GoalOptions {
  dds_domainid_t domain = 0;
  std::string ns;
  std::string p;          // "v1,v2,..."
  int64_t event = -1;     // a sequence number of --sequence
  std::string sequence;   // learning.json of `situated experiment learn`
  bool cancel = false;
  uint32_t id = 0;        // 0: from the clock
  double wait = 5.0;      // s for a planner and a detector to hear it
};

std::vector<float> parse_p(const std::string& text) {
  std::vector<float> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    size_t used = 0;
    float v = NAN;
    try {
      v = std::stof(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || !std::isfinite(v)) throw std::invalid_argument("--p: '" + part + "' is not a number");
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument("--p: no values");
  return out;
}

std::vector<float> p_of_event(const std::string& path, int64_t seq) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--sequence: cannot read " + path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("sequence")) throw std::invalid_argument(path + ": not a learning.json (no 'sequence')");
  for (const nlohmann::json& e : j["sequence"])
    if (e.value("seq", int64_t{-1}) == seq) return e["p"].get<std::vector<float>>();
  throw std::invalid_argument(path + ": no event " + std::to_string(seq) + " in 'sequence'");
}

int run_goal(const GoalOptions& o) {
  msgs::Goal g{};
  g.id = o.id != 0 ? o.id
                   : static_cast<uint32_t>(std::chrono::system_clock::now().time_since_epoch() / std::chrono::milliseconds(1));
  if (g.id == 0) g.id = 1;
  g.active = !o.cancel;
  std::vector<float> p;
  std::string source = "cancel";
  if (!o.cancel) {
    if (!o.p.empty() == (o.event >= 0)) throw std::invalid_argument("give exactly one of --p, --event (or --cancel)");
    if (!o.p.empty()) {
      p = parse_p(o.p);
      source = "p " + o.p;
    } else {
      if (o.sequence.empty()) throw std::invalid_argument("--event needs --sequence learning.json");
      p = p_of_event(o.sequence, o.event);
      source = "event " + std::to_string(o.event) + " of " + o.sequence;
    }
  }
  msgs::borrow(g.p, p);
  g.source = source.data();
  dds::Participant participant(o.domain);
  dds::Writer<msgs::Goal> w(participant, dds::ros_topic_name(o.ns, msgs::topics::kGoal),
                            msgs::topics::qos(msgs::topics::kGoal, false));
  // Latched: late joiners get it too; waiting for the planner and the detector makes sure the
  // ones running now have it before this process (and its history) goes.
  const bool heard = w.wait_for_matched(2, std::chrono::milliseconds(static_cast<int>(o.wait * 1000)));
  w.write(g);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::cout << "goal " << g.id << (o.cancel ? " cancelled" : " (" + source + ")") << " on domain " << o.domain
            << (heard ? "" : " (fewer than 2 readers: is the planner running?)") << "\n";
  return heard ? 0 : kExitFailure;
}
}  // namespace

void add_goal_command(CLI::App& app) {
  auto o = std::make_shared<GoalOptions>();
  CLI::App* c = app.add_subcommand("goal", "give the chaotic planner a goal (its sensory image p_d) on /goal");
  add_domain_option(*c, o->domain);
  c->add_option("--namespace", o->ns, "ROS namespace of the robot");
  c->add_option("--p", o->p, "p_d directly: v1,v2,... (P values)");
  c->add_option("--event", o->event, "p_d of this event of --sequence");
  c->add_option("--sequence", o->sequence, "learning.json of situated experiment learn (its 'sequence')");
  c->add_flag("--cancel", o->cancel, "cancel the active goal");
  c->add_option("--id", o->id, "goal id (default: from the clock)");
  c->add_option("--wait", o->wait, "s to wait for the planner and the branch detector")->capture_default_str();
  set_action(*c, [o] { return run_goal(*o); });
}

}  // namespace situated::tools
