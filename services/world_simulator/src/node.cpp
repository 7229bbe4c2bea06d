#include "situated/world_simulator/node.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/motion.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/subscription.hpp"
#include "situated/geometry/free_pose.hpp"
#include "situated/workspace/workspace.hpp"

namespace situated::world_simulator {

using namespace std::chrono_literals;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  p.add("workspace", &c.workspace, "workspace name (deploy/workspaces/) or path to a map_server .yaml or .txtpb");
  p.add("start", &c.start, "start pose 'x,y,theta' in m, m, rad (default: the workspace's, else picked from the seed)");
  p.add("start_clearance", &c.start_clearance, "m, clearance of a start pose picked from the seed");
  p.add("seed", &c.sim.seed, "seeds the sensor noise, wheel slip and a picked start pose");
  p.add("robot.radius", &c.sim.robot.radius, "m, radius of the disc robot");
  p.add("robot.wheel_base", &c.sim.robot.wheel_base, "m, distance between the wheels");
  p.add("robot.max_wheel_speed", &c.sim.robot.max_wheel_speed, "m/s, wheel speeds are saturated here");
  p.add("range_finder.beams", &c.sim.range_finder.beams, "beams of the range finder (paper: 24)");
  p.add("range_finder.arc", &c.sim.range_finder.arc, "rad, frontal arc of the range finder (paper: 160 deg)");
  p.add("range_finder.range_min", &c.sim.range_finder.range_min, "m, shortest measurable range (paper: 0.2)");
  p.add("range_finder.range_max", &c.sim.range_finder.range_max, "m, longest measurable range (paper: 5.0)");
  p.add("range_finder.period", &c.sim.range_finder.period, "s, one scan per period (paper: 0.15)");
  p.add("range_finder.noise_sigma", &c.sim.range_finder.noise_sigma, "m, additive Gaussian range noise");
  p.add("range_finder.noise_proportional", &c.sim.range_finder.noise_proportional, "fraction, range-proportional Gaussian noise");
  p.add("range_finder.dropout_probability", &c.sim.range_finder.dropout_probability, "per beam, probability of an invalid (NaN) reading");
  p.add("slip_sigma", &c.sim.slip_sigma, "fraction, per-wheel Gaussian encoder error per period");
  p.add("substep", &c.sim.substep, "s, integration and collision-check step");
  p.add("max_sim_time", &c.max_sim_time, "s, stop after this much simulated time (0: until stopped)");
  p.add("step_timeout", &c.step_timeout, "s, lock-step: warn when a command takes longer than this");
  p.add("resend_after", &c.resend_after, "s, lock-step: send the scan again when no command came in this time");
  p.add("wait_truth_subscribers", &c.wait_truth_subscribers, "lock-step: send the first scan only once this many /ground_truth readers listen");
  p.add("summary_file", &c.summary_file, "write a JSON summary here at exit (steps, collisions, path)");
}

geometry::Pose2 parse_pose(const std::string& text) {
  std::stringstream ss(text);
  std::string part;
  double v[3];
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n >= 3) throw std::invalid_argument("start: expected 'x,y,theta', got '" + text + "'");
    try {
      size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size() && part.find_first_not_of(" ", used) != std::string::npos) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw std::invalid_argument("start: '" + part + "' is not a number in '" + text + "'");
    }
    if (!std::isfinite(v[n])) throw std::invalid_argument("start: non-finite value in '" + text + "'");
    ++n;
  }
  if (n != 3) throw std::invalid_argument("start: expected 'x,y,theta', got '" + text + "'");
  return {v[0], v[1], v[2]};
}

namespace {
msgs::Odometry odometry(const geometry::Pose2& pose, double v, double w, double t, const char* frame, const char* child) {
  msgs::Odometry m{};
  m.header.stamp = msgs::to_stamp(t);
  m.header.frame_id = const_cast<char*>(frame);
  m.child_frame_id = const_cast<char*>(child);
  m.pose.pose.position.x = pose.x;
  m.pose.pose.position.y = pose.y;
  m.pose.pose.orientation.z = std::sin(0.5 * pose.theta);
  m.pose.pose.orientation.w = std::cos(0.5 * pose.theta);
  m.twist.twist.linear.x = v;
  m.twist.twist.angular.z = w;
  return m;
}

const char* check_obstacle(const msgs::Obstacle& o) {
  if (o.action > msgs::obstacle::kClear) return "unknown action";
  if (o.action != msgs::obstacle::kAdd) return nullptr;
  if (!std::isfinite(o.x) || !std::isfinite(o.y)) return "non-finite centre";
  if (o.shape == msgs::obstacle::kCircle) return (std::isfinite(o.radius) && o.radius > 0.0) ? nullptr : "radius must be > 0";
  if (o.shape == msgs::obstacle::kBox)
    return (std::isfinite(o.size_x) && std::isfinite(o.size_y) && std::isfinite(o.yaw) && o.size_x > 0.0 && o.size_y > 0.0)
               ? nullptr
               : "box sizes must be > 0 and yaw finite";
  return "unknown shape";
}
}  // namespace

int run(service::Context& ctx, const NodeConfig& cfg) {
  validate(cfg.sim);
  workspace::Workspace ws = workspace::load_workspace(workspace::resolve_workspace(cfg.workspace, workspace::default_search_dirs()).string());
  geometry::Pose2 start;
  if (!cfg.start.empty()) start = parse_pose(cfg.start);
  else if (ws.start) start = *ws.start;
  else start = geometry::pick_free_pose(ws.world, cfg.start_clearance, cfg.sim.seed);
  if (!ws.world.is_free(start.position(), cfg.sim.robot.radius))
    throw std::invalid_argument("start: pose (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                                ") is inside a wall of " + ws.source_path);
  ctx.log->info("workspace '{}' from {}, start ({:.2f}, {:.2f}, {:.2f})", ws.name, ws.source_path, start.x, start.y, start.theta);

  const bool ls = ctx.lockstep;
  namespace t = msgs::topics;
  dds::Writer<msgs::LaserScan> scan_out(ctx.participant, ctx.topic(t::kScan), t::qos(t::kScan, ls));
  dds::Writer<msgs::Odometry> odom_out(ctx.participant, ctx.topic(t::kOdom), t::qos(t::kOdom, ls));
  dds::Writer<msgs::Odometry> truth_out(ctx.participant, ctx.topic(t::kGroundTruth), t::qos(t::kGroundTruth, ls));
  dds::Writer<msgs::Collision> coll_out(ctx.participant, ctx.topic(t::kCollision), t::qos(t::kCollision, ls));
  dds::WaitSet waitset(ctx.participant, &ctx.shutdown);

  SimState s = initial_state(cfg.sim, start);
  const RangeFinderConfig& rf = cfg.sim.range_finder;
  // Commands and obstacles are taken by the simulation loop itself (polled), under `mu` in
  // lock-step, where they are also taken in the commands' delivery thread.
  std::mutex mu;
  bool got = false;  // a command answered the current scan
  service::Subscription<msgs::MotionCommand> motion_in(ctx, t::kCmdMotion, "a /cmd_motion", mu, [&](const msgs::MotionCommand& m) {
    got = true;
    if (const char* why = msgs::check_motion(m)) {
      set_command(s, 0.0, 0.0);
      throw service::Dropped(fmt::format("{}; stopping", why));
    }
    set_setpoint(s, msgs::setpoint_of(m));
  });
  service::Subscription<msgs::Twist> cmd_in(ctx, t::kCmdVel, "a /cmd_vel", mu, [&](const msgs::Twist& tw) {
    got = true;  // the answer to this scan, even an unusable one (then the robot stops)
    if (!std::isfinite(tw.linear.x) || !std::isfinite(tw.angular.z)) {
      set_command(s, 0.0, 0.0);
      throw service::Dropped("non-finite values");
    }
    set_command(s, tw.linear.x, tw.angular.z);
  });
  service::Subscription<msgs::Obstacle> obst_in(ctx, t::kObstacles, "an obstacle message", mu, [&](const msgs::Obstacle& o) {
    if (const char* why = check_obstacle(o)) throw service::Dropped(why);
    if (o.action == msgs::obstacle::kClear) ws.world.clear_obstacles();
    else if (o.action == msgs::obstacle::kRemove) ws.world.remove_obstacle(o.id);
    else {
      geometry::TemporaryObstacle g;
      g.id = o.id;
      g.shape = o.shape == msgs::obstacle::kCircle ? geometry::ObstacleShape::kCircle : geometry::ObstacleShape::kBox;
      g.centre = geometry::Vec2(o.x, o.y);
      g.radius = o.radius;
      g.size_x = o.size_x;
      g.size_y = o.size_y;
      g.yaw = o.yaw;
      ws.world.add_obstacle(g);
    }
    ctx.log->info("obstacle {} {}", o.id, o.action == msgs::obstacle::kAdd ? "added" : "removed");
  });

  auto apply_obstacles = [&] { obst_in.take_all(); };
  std::vector<float> ranges;  // the current scan, kept for a lock-step resend
  auto write_scan = [&] {
    msgs::LaserScan m{};
    m.header.stamp = msgs::to_stamp(s.time);
    m.header.frame_id = const_cast<char*>("base_scan");
    m.angle_min = static_cast<float>(beam_angle(rf, 0));
    m.angle_max = static_cast<float>(beam_angle(rf, rf.beams - 1));
    m.angle_increment = static_cast<float>(rf.arc / (rf.beams - 1));
    m.time_increment = 0.0f;
    m.scan_time = static_cast<float>(rf.period);
    m.range_min = static_cast<float>(rf.range_min);
    m.range_max = static_cast<float>(rf.range_max);
    msgs::borrow(m.ranges, ranges);
    // Odometry first: the branch detector pairs each scan with the odometry of its time.
    odom_out.write(odometry(s.odom, s.linear, s.angular, s.time, "odom", "base_link"));
    scan_out.write(m);
  };
  auto publish = [&] {
    ranges = scan(cfg.sim, ws.world, s);
    truth_out.write(odometry(s.pose, s.linear, s.angular, s.time, "map", "base_link"));
    write_scan();
  };
  auto advance = [&] {
    apply_obstacles();
    const StepReport r = step(cfg.sim, ws.world, s);
    if (r.collided) {
      ctx.log->warn("collision #{} at ({:.2f}, {:.2f}), t={:.2f}s", s.collisions, r.collision_pose.x, r.collision_pose.y, s.time);
      msgs::Collision c{};
      c.header.stamp = msgs::to_stamp(s.time);
      c.header.frame_id = const_cast<char*>("map");
      c.count = s.collisions;
      c.x = r.collision_pose.x;
      c.y = r.collision_pose.y;
      coll_out.write(c);
    }
  };
  // The base follows a motion set-point (/cmd_motion) when a writer of them is matched, else
  // plain twists (/cmd_vel: teleoperation, another controller). In lock-step one command
  // answers each scan; twists beside set-points are the same command and are dropped.
  // Whether a command answered the current scan.
  auto take_command = [&] {
    got = false;
    motion_in.take_all(ls ? 1 : 64);
    // Only a scan without a set-point asks whether a writer of them is matched (in lock-step,
    // then the answer is still to come).
    if (got || (ls && motion_in.reader().matched() > 0)) {
      cmd_in.reader().take_each([](const msgs::Twist&) {});
      return got;
    }
    cmd_in.take_all(ls ? 1 : 64);
    return got;
  };
  const bool limited = cfg.max_sim_time > 0.0;
  auto wall0 = std::chrono::steady_clock::now();

  if (ls) {
    ctx.waiting(fmt::format("lock-step, workspace {}: waiting for a reader of {}, a writer of {} or {} and {} reader(s) of {}",
                            ws.name, scan_out.topic_name(), motion_in.topic_name(), cmd_in.topic_name(),
                            cfg.wait_truth_subscribers, truth_out.topic_name()));
    auto commanded = [&] { return cmd_in.reader().matched() > 0 || motion_in.reader().matched() > 0; };
    // An experiment's recorder of true poses is heard from the first scan: no event without its pose.
    auto heard = [&] { return truth_out.wait_for_matched(cfg.wait_truth_subscribers, 200ms); };
    while (!ctx.shutdown.requested() && !(scan_out.wait_for_matched(1, 200ms) && commanded() && heard()))
      cmd_in.reader().wait_for_matched(1, 50ms);
    // A commander of set-points writes /cmd_motion and /cmd_vel from one participant: give the
    // second writer the moment its discovery takes, so that the first scan is answered by it.
    if (motion_in.reader().matched() == 0) motion_in.reader().wait_for_matched(1, 1000ms);
    ctx.ready("lock-step, workspace " + ws.name);
    // Each command answers the current scan: step, then publish the next scan, all in the
    // delivery thread of /cmd_vel (no thread hand-off per cycle). The main thread resends a
    // scan nobody answered and ends the run.
    bool finished = false;
    auto answered = std::chrono::steady_clock::now();
    auto on_commands = [&] {
      std::lock_guard<std::mutex> lock(mu);
      if (finished) return;
      if (!take_command()) return;
      advance();
      answered = std::chrono::steady_clock::now();
      if (limited && s.time >= cfg.max_sim_time) {
        finished = true;
        waitset.wake();
        return;
      }
      publish();
    };
    {
      std::lock_guard<std::mutex> lock(mu);
      wall0 = std::chrono::steady_clock::now();
      answered = wall0;
      publish();
    }
    cmd_in.reader().on_data_available(on_commands);
    motion_in.reader().on_data_available(on_commands);
    auto resent = wall0;
    auto warned = wall0;
    while (waitset.wait(50ms)) {
      std::lock_guard<std::mutex> lock(mu);
      if (finished) break;
      const auto now = std::chrono::steady_clock::now();
      // A scan can be missed by a subscriber that matched a moment too late (at start-up, or
      // after a restart): send the same scan again. The branch detector answers each stamp
      // once, so a resend never yields a second command.
      const auto since = now - std::max(answered, resent);
      if (since > std::chrono::duration<double>(cfg.resend_after)) {
        ctx.log->debug("no /cmd_vel for the scan at t={:.2f}s: sending it again", s.time);
        write_scan();
        resent = now;
      }
      if (now - std::max(answered, warned) > std::chrono::duration<double>(cfg.step_timeout)) {
        ctx.log->warn("no /cmd_vel for the scan at t={:.2f}s after {:.1f}s; still waiting", s.time,
                      std::chrono::duration<double>(now - answered).count());
        warned = now;
      }
    }
    cmd_in.reader().on_data_available([] {});
    motion_in.reader().on_data_available([] {});
  } else {
    ctx.ready(fmt::format("real time, {:.0f} ms period, workspace {}", rf.period * 1e3, ws.name));
    auto next = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(rf.period));
    while (!ctx.shutdown.requested() && !(limited && s.time >= cfg.max_sim_time)) {
      publish();
      next += period;
      while (!ctx.shutdown.requested()) {
        const auto now = std::chrono::steady_clock::now();
        if (now >= next) break;
        waitset.wait(next - now);  // woken early only by shutdown
      }
      take_command();
      advance();
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  ctx.log->info("simulated {:.1f}s in {} steps ({:.1f}s wall), {} collisions, path {:.1f} m", s.time, s.steps, wall,
                s.collisions, s.path);
  if (!cfg.summary_file.empty()) {
    nlohmann::json j{{"steps", s.steps},           {"sim_seconds", s.time}, {"wall_seconds", wall},
                     {"collisions", s.collisions}, {"path_m", s.path},      {"workspace", ws.source_path}};
    std::ofstream(cfg.summary_file) << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace situated::world_simulator
