#include "situated/branch_detector/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "situated/branch_detector/gate.hpp"
#include "situated/branch_detector/pairing.hpp"
#include "situated/msgs/stamp.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/motion.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/subscription.hpp"

namespace situated::branch_detector {

using namespace std::chrono_literals;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  DetectorConfig& d = c.detector;
  p.add("base_tracking", &d.base_tracking, "the base tracks a set-point between scans (eq. (1) carried forward, stops and turns ended exactly); false: a twist held until the next scan");
  p.add("interpolate_events", &d.interpolate_events, "branch places between scans: births midway, Delta T as path at `speed`, refractory and p^l from there");
  p.add("speed", &d.speed, "m/s, forward speed (paper: 0.3)");
  p.add("k_p", &d.k_p, "m/s per rad, gain of eq. (1) V_dif = k_p * theta_f");
  p.add("wheel_base", &d.wheel_base, "m, turns V_dif into a yaw rate");
  p.add("max_yaw_rate", &d.max_yaw_rate, "rad/s, limit of the commanded yaw rate");
  p.add("confirm_lag", &d.confirm_lag, "s, Delta T: a new maximum must persist this long to be a branch");
  p.add("match_gate", &d.match_gate, "rad, largest jump of a tracked maximum between scans");
  p.add("refractory_distance", &d.refractory_distance, "m, travel after an event during which new maxima are absorbed");
  p.add("terminal_refractory", &d.terminal_refractory, "m, travel after a terminal point during which new maxima are absorbed");
  p.add("turning_gate", &d.turning_gate, "rad, new maxima born while the focus is further off the heading are absorbed (>= pi: never)");
  p.add("focus_tie", &d.focus_tie, "rad, after a turn maxima this close to equally far off the heading are a tie, won by the preferred side");
  p.add("terminal_range", &d.terminal_range, "m, forward range below which the robot is at a dead end");
  p.add("terminal_half_angle", &d.terminal_half_angle, "rad, half-width of the forward cone of the terminal test");
  p.add("turn_rate", &d.turn_rate, "rad/s, yaw rate of the 180 degree turn at a terminal point");
  p.add("turn_from_wall", &d.turn_from_wall, "the 180 degree turn is taken from the end wall's normal (false: from the arrival heading)");
  p.add("wall_fit_half_angle", &d.wall_fit_half_angle, "rad, beams of the end wall's line fit");
  p.add("max_wall_skew", &d.max_wall_skew, "rad, a fitted end wall more oblique than this is ignored (the turn is pi)");
  p.add("turn_tolerance", &d.turn_tolerance, "rad, the turn ends this close to pi");
  p.add("prefer_rightmost", &d.prefer_rightmost, "with several new maxima at once take the right-most (false: left-most)");
  p.add("side_tie", &d.side_tie, "rad, where the new maximum and the focus are this close to equally far off the heading (a fork), x = 1 takes the left one and x = 0 the right (0: x = 1 transfers, the paper)");
  p.add("opening_gap", &d.opening_gap, "m, a new maximum is a branch only if its basin showed an occlusion edge this deep during its Delta T (or, running out of the arc, an occluding corner seen within opening_memory lies beyond it); the far corner of a room or bend is none (0: every new maximum, the paper)");
  p.add("opening_memory", &d.opening_memory, "m of travel over which occluding corners are remembered for a maximum whose basin runs out of the arc");
  p.add("safety_distance", &d.safety_distance, "m, beams closer than this push the robot away");
  p.add("k_repulse", &d.k_repulse, "rad/s per 1/m, gain of the potential-field push");
  p.add("robot_radius", &d.robot_radius, "m, robot radius for the clear-path test of a heading");
  p.add("path_margin", &d.path_margin, "m, extra lateral clearance the path of a heading keeps");
  p.add("path_lookahead", &d.path_lookahead, "m, length of the straight path tested for a heading");
  p.add("heading_step", &d.heading_step, "rad, resolution of the search for a clear heading");
  p.add("slow_distance", &d.slow_distance, "m, below this forward range the speed ramps down");
  p.add("min_speed_fraction", &d.min_speed_fraction, "fraction of speed kept at the terminal range");
  p.add("branch_probability", &d.branch_probability, "p(x = 1) of the random wandering policy (paper: 0.5)");
  p.add("seed", &d.seed, "seed of the random wandering policy");
  p.add("wait_event_subscribers", &c.wait_event_subscribers, "lock-step: wait for this many /branch_event readers before starting");
  p.add("odom_wait", &c.odom_wait, "s, lock-step: how long a profile waits for odometry of its time");
  p.add("plan_wait", &c.plan_wait, "s, while a goal is active the robot stops after each event this long at most for /plan (0: never)");
  p.add("plan_steps_terminals", &d.plan_steps_terminals, "a terminal point takes (and ignores) the plan's next entry");
  p.add("terminal_overshoot", &d.terminal_overshoot, "m, the base stops this far inside the terminal range");
  p.add("centring_range", &d.centring_range, "m, walls on both sides nearer than this centre the robot (0: off; beyond the paper)");
  p.add("k_centre", &d.k_centre, "rad per unit offset, heading lean toward the corridor's middle");
  p.add("contact_distance", &d.contact_distance, "m, a beam this short is a contact: back off and turn away");
  p.add("stall_scans", &d.stall_scans, "scans of measured speed (/odom twist) below stall_fraction of the command: back off");
  p.add("stall_fraction", &d.stall_fraction, "fraction of the commanded speed below which a scan counts as stalled (0: off)");
  p.add("backoff_distance", &d.backoff_distance, "m, backwards path of a recovery");
  p.add("backoff_speed", &d.backoff_speed, "m/s, speed of that back-off");
  p.add("recovery_turn", &d.recovery_turn, "rad, in-place turn away from the nearest obstacle after the back-off");
}

namespace {
const char* check_profile(const msgs::RangeProfile& p) {
  if (p.profile._length == 0 || p.profile._length != p.ranges._length) return "profile/ranges empty or of different sizes";
  if (!std::isfinite(p.angle_min) || !std::isfinite(p.angle_increment)) return "angle fields not finite";
  for (uint32_t i = 0; i < p.profile._length; ++i)
    if (!std::isfinite(p.profile._buffer[i]) || !std::isfinite(p.ranges._buffer[i])) return "NaN or inf in ranges/profile";
  for (uint32_t i = 0; i < p.maxima._length; ++i)
    if (p.maxima._buffer[i] < 0 || static_cast<uint32_t>(p.maxima._buffer[i]) >= p.profile._length)
      return "maxima index out of range";
  return nullptr;
}
}  // namespace

int run(service::Context& ctx, const NodeConfig& cfg) {
  Detector det(cfg.detector);
  const bool ls = ctx.lockstep;
  dds::Writer<msgs::MotionCommand> motion(ctx.participant, ctx.topic(msgs::topics::kCmdMotion),
                                         msgs::topics::qos(msgs::topics::kCmdMotion, ls));
  dds::Writer<msgs::Twist> cmd(ctx.participant, ctx.topic(msgs::topics::kCmdVel), msgs::topics::qos(msgs::topics::kCmdVel, ls));
  dds::Writer<msgs::BranchEvent> events(ctx.participant, ctx.topic(msgs::topics::kBranchEvent),
                                        msgs::topics::qos(msgs::topics::kBranchEvent, ls));
  if (ls) {
    ctx.log->info("lock-step: waiting for a reader of {} or {} and {} reader(s) of {}", motion.topic_name(),
                  cmd.topic_name(), cfg.wait_event_subscribers, events.topic_name());
    auto commanded = [&] { return motion.matched() > 0 || cmd.matched() > 0; };
    // On /health meanwhile: the robot is held until its listeners are there (`situated scenario`
    // waits for the services to be heard, then listens).
    ctx.waiting(fmt::format("lock-step: the robot starts once a reader hears {} or {} and {} hear {}", motion.topic_name(),
                            cmd.topic_name(), cfg.wait_event_subscribers, events.topic_name()));
    while (!ctx.shutdown.requested() &&
           !(commanded() && events.wait_for_matched(cfg.wait_event_subscribers, 200ms)))
      cmd.wait_for_matched(1, 50ms);
  }
  uint64_t n_events = 0;

  double last_stamp = -std::numeric_limits<double>::infinity();
  uint64_t duplicates = 0;
  // Where the robot stops at an event: for the planner's answer, or held by an experiment's gate.
  EventGate gate(cfg.plan_wait);
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  uint32_t last_event_seq = 0;
  bool any_event = false;
  uint64_t plans_applied = 0, plan_timeouts = 0;
  auto apply_plan = [&](const msgs::Plan& m) {
    std::vector<uint8_t> program(m.program._buffer, m.program._buffer + m.program._length);
    for (uint8_t x : program)
      if (x > 1) throw std::invalid_argument("program entry " + std::to_string(x) + " is not 0 or 1");
    // The program starts at event situation_seq + 1; drop the entries of events already past.
    const uint32_t passed = any_event && last_event_seq > m.situation_seq ? last_event_seq - m.situation_seq : 0;
    if (m.status == msgs::plan_status::kNew) {
      program.erase(program.begin(), program.begin() + std::min<size_t>(passed, program.size()));
      det.set_plan(program);
    } else if (m.status == msgs::plan_status::kNone || m.status == msgs::plan_status::kDone) {
      det.set_plan({});
    } else if (m.status != msgs::plan_status::kContinue) {
      throw std::invalid_argument("unknown status " + std::to_string(m.status));
    }
    ++plans_applied;
    gate.on_plan(m.situation_seq);
  };
  // The set-point on /cmd_motion for a base that tracks it, the same command as a twist on
  // /cmd_vel for one that holds it until the next scan (a ROS 2 robot).
  auto send_command = [&](const PendingProfile& p, const MotionSetpoint& sp) {
    msgs::MotionCommand m{};
    m.header.stamp = msgs::to_stamp(p.stamp);
    m.header.frame_id = const_cast<char*>(p.frame.c_str());
    msgs::fill(m, sp);
    motion.write(m);
    const WheelTwist held = initial_twist(sp);
    msgs::Twist tw{};
    tw.linear.x = held.linear;
    tw.angular.z = held.angular;
    cmd.write(tw);
  };
  auto process = [&](const PendingProfile& p, const Odometry& o) {
    // Each stamp is answered once: a scan sent again (lock-step resend) is not a new step.
    if (p.stamp <= last_stamp) {
      ++duplicates;
      return;
    }
    last_stamp = p.stamp;
    const EventGate::Check c = gate.check(now());
    if (c.plan_timed_out) {
      ++plan_timeouts;
      ctx.log->warn("no plan for event {} within {:.1f}s: going on", last_event_seq, cfg.plan_wait);
    }
    if (c.hold) {  // stopped at the event while the planner works or the gate holds
      send_command(p, MotionSetpoint{});
      return;
    }
    ProfileView v{p.stamp, p.angle_min, p.angle_increment, p.ranges, p.profile, p.maxima};
    const StepResult r = det.step(v, o);
    if (r.event) {
      const Event& e = *r.event;
      msgs::BranchEvent m{};
      m.header.stamp = msgs::to_stamp(e.stamp);
      m.header.frame_id = const_cast<char*>(p.frame.c_str());
      m.seq = e.seq;
      m.kind = static_cast<uint8_t>(e.kind);
      m.decision = e.decision;
      m.decision_source = static_cast<uint8_t>(e.source);
      m.travel_distance = static_cast<float>(e.travel_distance);
      std::vector<float> prof = e.profile;
      msgs::borrow(m.profile, prof);
      m.awaiting_plan = gate.on_event(e.seq, now());
      events.write(m);
      ++n_events;
      last_event_seq = e.seq;
      any_event = true;
      ctx.log->debug("event {} kind {} x={} d={:.2f}", e.seq, m.kind, e.decision, e.travel_distance);
    }
    // A robot that stops at this event stops at its own scan: how long it then waits changes nothing.
    send_command(p, gate.holding() ? MotionSetpoint{} : r.command);
  };

  std::mutex mu;  // one cycle at a time, whichever thread delivers the data
  Pairing pairing(PairingConfig{ls, cfg.odom_wait});
  service::Subscription<msgs::Odometry> odom_in(ctx, msgs::topics::kOdom, "an odometry message", mu, [&](const msgs::Odometry& m) {
    const double t = msgs::from_stamp(m.header.stamp);
    const Odometry o{m.pose.pose.position.x, m.pose.pose.position.y, msgs::yaw_of(m.pose.pose.orientation),
                     m.twist.twist.linear.x};
    if (!std::isfinite(t) || !std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.yaw))
      throw service::Dropped("non-finite stamp or pose");
    pairing.add_odom(t, o);
  });
  service::Subscription<msgs::RangeProfile> prof_in(ctx, msgs::topics::kRangeProfile, "a range profile", mu, [&](const msgs::RangeProfile& m) {
    if (const char* why = check_profile(m)) throw service::Dropped(why);
    PendingProfile p;
    p.stamp = msgs::from_stamp(m.header.stamp);
    p.frame = m.header.frame_id ? m.header.frame_id : "";
    p.angle_min = m.angle_min;
    p.angle_increment = m.angle_increment;
    const auto ranges = msgs::as_span(m.ranges), profile = msgs::as_span(m.profile);
    const auto maxima = msgs::as_span(m.maxima);
    p.ranges.assign(ranges.begin(), ranges.end());
    p.profile.assign(profile.begin(), profile.end());
    p.maxima.assign(maxima.begin(), maxima.end());
    pairing.add_profile(std::move(p), now());
  });
  // Each profile with the odometry of its time (lock-step), or the latest (real time). Called
  // under the lock.
  auto pair = [&] {
    odom_in.take_all();
    prof_in.take_all();
    for (const Paired& p : pairing.ready(now())) {
      if (!p.exact && ls)
        ctx.log->warn("no odometry for the profile at t={:.3f}s after {:.1f}s: using the latest", p.profile.stamp, p.waited);
      process(p.profile, p.odom);
    }
  };
  service::Subscription<msgs::Goal> goal_in(ctx, msgs::topics::kGoal, "goal", mu, [&](const msgs::Goal& m) {
    gate.on_goal(m.id, m.active);
    ctx.log->info("goal {} {}", m.id, m.active ? "active: stopping after each event for the plan" : "cancelled");
    if (!m.active) det.set_plan({});
  }, dds::QosProfile::reader_for(msgs::topics::qos(msgs::topics::kGoal, ls)));
  service::Subscription<msgs::Plan> plan_in(ctx, msgs::topics::kPlan, "plan", mu, [&](const msgs::Plan& m) {
    try {
      apply_plan(m);
    } catch (const std::exception& e) {
      throw service::Dropped(fmt::format("{}: {}", m.id, e.what()));
    }
    ctx.log->debug("plan {} for event {}: status {}, {} steps", m.id, m.situation_seq, m.status, m.program._length);
  }, dds::QosProfile::reader_for(msgs::topics::qos(msgs::topics::kPlan, ls)));
  service::Subscription<msgs::DetectorGate> gate_in(ctx, msgs::topics::kDetectorGate, "a gate command", mu, [&](const msgs::DetectorGate& m) {
    gate.on_gate(m.enabled, m.through_seq, m.goal_id);
    ctx.log->debug("gate {}: through event {}, goal {}", m.enabled ? "on" : "off", m.through_seq, m.goal_id);
  }, dds::QosProfile::reader_for(msgs::topics::qos(msgs::topics::kDetectorGate, ls)));
  gate_in.start();
  goal_in.start();
  plan_in.start();
  // Profiles and odometry are handled in Cyclone's delivery thread as they arrive; the main
  // thread only ends a lock-step wait for odometry that never comes.
  odom_in.start(pair);
  prof_in.start(pair);
  ctx.ready(fmt::format("{} + {} -> {} + {}", prof_in.topic_name(), odom_in.topic_name(), cmd.topic_name(), events.topic_name()));
  dds::WaitSet ws(ctx.participant, &ctx.shutdown);
  while (ws.wait(200ms)) {
    std::lock_guard<std::mutex> lock(mu);
    pair();
  }
  std::lock_guard<std::mutex> lock(mu);
  const uint64_t dropped = odom_in.dropped() + prof_in.dropped() + goal_in.dropped() + plan_in.dropped() + gate_in.dropped();
  ctx.log->info("published {} events, dropped {} messages, ignored {} repeated profiles, {} plans applied, {} plan waits timed out",
                n_events, dropped, duplicates, plans_applied, plan_timeouts);
  return 0;
}

}  // namespace situated::branch_detector
