#include "situated/world_simulator/sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace situated::world_simulator {

namespace {
void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("world_simulator.") + field + ": " + why);
}
double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}
// Exact pose update for constant (v, w) over dt: an arc, or a line when w is ~0.
geometry::Pose2 integrate(const geometry::Pose2& p, double v, double w, double dt) {
  constexpr double kStraight = 1e-9;  // rad/s below which the arc is a line
  geometry::Pose2 q = p;
  if (std::abs(w) < kStraight) {
    q.x += v * dt * std::cos(p.theta);
    q.y += v * dt * std::sin(p.theta);
  } else {
    const double th1 = p.theta + w * dt;
    q.x += v / w * (std::sin(th1) - std::sin(p.theta));
    q.y -= v / w * (std::cos(th1) - std::cos(p.theta));
    q.theta = th1;
  }
  q.theta = wrap(q.theta);
  return q;
}
}  // namespace

SimConfig default_sim_config() { return SimConfig{}; }

void validate(const SimConfig& c) {
  require(c.robot.radius > 0.0, "robot.radius", "must be > 0 m");
  require(c.robot.wheel_base > 0.0, "robot.wheel_base", "must be > 0 m");
  require(c.robot.max_wheel_speed > 0.0, "robot.max_wheel_speed", "must be > 0 m/s");
  require(c.range_finder.beams >= 2, "range_finder.beams", "must be >= 2");
  require(c.range_finder.arc > 0.0 && c.range_finder.arc <= 2.0 * std::numbers::pi, "range_finder.arc",
          "must be in (0, 2 pi] rad");
  require(c.range_finder.range_min >= 0.0 && c.range_finder.range_max > c.range_finder.range_min,
          "range_finder.range_max", "must exceed range_min >= 0");
  require(c.range_finder.period > 0.0, "range_finder.period", "must be > 0 s");
  require(c.range_finder.noise_sigma >= 0.0, "range_finder.noise_sigma", "must be >= 0 m");
  require(c.range_finder.noise_proportional >= 0.0, "range_finder.noise_proportional", "must be >= 0");
  require(c.range_finder.dropout_probability >= 0.0 && c.range_finder.dropout_probability <= 1.0,
          "range_finder.dropout_probability", "must be in [0, 1]");
  require(c.slip_sigma >= 0.0, "slip_sigma", "must be >= 0");
  require(c.substep > 0.0 && c.substep <= c.range_finder.period, "substep", "must be in (0, period] s");
}

SimState initial_state(const SimConfig& cfg, const geometry::Pose2& start) {
  SimState s;
  s.pose = start;
  s.rng = Rng(cfg.seed);
  return s;
}

double beam_angle(const RangeFinderConfig& rf, int i) {
  return -0.5 * rf.arc + rf.arc * static_cast<double>(i) / static_cast<double>(rf.beams - 1);
}

void set_command(SimState& s, double linear, double angular) {
  MotionSetpoint sp;
  sp.linear = std::isfinite(linear) ? linear : 0.0;
  sp.angular = std::isfinite(angular) ? angular : 0.0;
  set_setpoint(s, sp);
}

void set_setpoint(SimState& s, const MotionSetpoint& sp) {
  const bool ok = std::isfinite(sp.linear) && std::isfinite(sp.angular) && std::isfinite(sp.heading) &&
                  std::isfinite(sp.yaw_gain) && !std::isnan(sp.max_yaw_rate) && !std::isnan(sp.stop_after) &&
                  !std::isnan(sp.yaw_limit);
  s.setpoint = ok ? sp : MotionSetpoint{};
  s.progress = MotionProgress{};
}

namespace {
struct Wheels {
  double vr = 0.0, vl = 0.0;  // m/s
};
// Differential drive: wheel speeds from (v, w), saturated per wheel.
Wheels wheels(const RobotConfig& robot, const WheelTwist& t) {
  const double b = robot.wheel_base;
  Wheels wh{t.linear + 0.5 * b * t.angular, t.linear - 0.5 * b * t.angular};
  const double lim = robot.max_wheel_speed;
  const double over = std::max({1.0, std::abs(wh.vr) / lim, std::abs(wh.vl) / lim});
  wh.vr /= over;
  wh.vl /= over;
  return wh;
}
}  // namespace

StepReport step(const SimConfig& cfg, const geometry::World& world, SimState& s) {
  StepReport report;
  const double b = cfg.robot.wheel_base;
  // Encoders: each wheel misreads by a Gaussian fraction for this period (slip).
  const double slip_r = 1.0 + cfg.slip_sigma * (cfg.slip_sigma > 0.0 ? s.rng.normal() : 0.0);
  const double slip_l = 1.0 + cfg.slip_sigma * (cfg.slip_sigma > 0.0 ? s.rng.normal() : 0.0);

  const double period = cfg.range_finder.period;
  const int n_sub = std::max(1, static_cast<int>(std::lround(period / cfg.substep)));
  const double dt = period / n_sub;
  const double search = cfg.robot.radius * 2.0;
  const geometry::Pose2 before = s.pose;
  double moved = 0.0;
  for (int k = 0; k < n_sub; ++k) {
    // The base's control tick: the set-point tracked from what the encoders report.
    const Wheels wh = wheels(cfg.robot, track(s.setpoint, s.progress, dt));
    const double v = 0.5 * (wh.vr + wh.vl);
    const double w = (wh.vr - wh.vl) / b;
    const double v_odo = 0.5 * (wh.vr * slip_r + wh.vl * slip_l);
    const double w_odo = (wh.vr * slip_r - wh.vl * slip_l) / b;
    const geometry::Pose2 next = integrate(s.pose, v, w, dt);
    const double clear = world.clearance(geometry::Vec2(next.x, next.y), search);
    // A move is blocked if it ends in contact, unless it moves away from what it touches
    // (so a robot that touched a wall can back off or slide out, never go deeper).
    const bool into_wall = clear < cfg.robot.radius &&
                           clear <= world.clearance(geometry::Vec2(s.pose.x, s.pose.y), search);
    if (into_wall && v != 0.0) {
      // Blocked: the disc would overlap a wall. Rotate in place, do not translate.
      if (!s.blocked) {
        ++s.collisions;
        report.collided = true;
        report.collision_pose = s.pose;
      }
      s.blocked = true;
      s.pose.theta = wrap(s.pose.theta + w * dt);
    } else {
      moved += std::hypot(next.x - s.pose.x, next.y - s.pose.y);
      s.pose = next;
      s.blocked = false;
    }
    // The odometry integrates what the encoders report, blocked or not (the wheels spin).
    s.odom = integrate(s.odom, v_odo, w_odo, dt);
    s.progress.turned += w_odo * dt;
    s.progress.travelled += std::abs(v_odo) * dt;
  }
  s.path += moved;
  s.linear = moved / period;
  s.angular = wrap(s.pose.theta - before.theta) / period;
  s.time = static_cast<double>(++s.steps) * period;
  return report;
}

std::vector<float> scan(const SimConfig& cfg, const geometry::World& world, SimState& s) {
  const RangeFinderConfig& rf = cfg.range_finder;
  std::vector<float> out(static_cast<size_t>(rf.beams));
  const geometry::Vec2 origin(s.pose.x, s.pose.y);
  // Rays reach a little past range_max so that noise can push a far reading either way.
  const double reach = rf.range_max * 1.5;
  for (int i = 0; i < rf.beams; ++i) {
    double r = world.raycast(origin, s.pose.theta + beam_angle(rf, i), reach);
    if (rf.noise_sigma > 0.0) r += rf.noise_sigma * s.rng.normal();
    if (rf.noise_proportional > 0.0) r += r * rf.noise_proportional * s.rng.normal();
    float v;
    if (rf.dropout_probability > 0.0 && s.rng.bernoulli(rf.dropout_probability))
      v = std::numeric_limits<float>::quiet_NaN();
    else if (r > rf.range_max)
      v = std::numeric_limits<float>::infinity();
    else if (r < rf.range_min)
      v = -std::numeric_limits<float>::infinity();
    else
      v = static_cast<float>(r);
    out[static_cast<size_t>(i)] = v;
  }
  return out;
}

}  // namespace situated::world_simulator
