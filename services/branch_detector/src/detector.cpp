#include "situated/branch_detector/detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "situated/sensor_driver/range_profile.hpp"

namespace situated::branch_detector {

namespace {
constexpr double kPi = std::numbers::pi;

double wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("branch_detector.") + field + ": " + why);
}
}  // namespace

DetectorConfig default_detector_config() { return DetectorConfig{}; }

void validate(const DetectorConfig& c) {
  require(c.speed > 0.0 && std::isfinite(c.speed), "speed", "must be > 0 m/s");
  require(std::isfinite(c.k_p), "k_p", "must be finite");
  require(c.wheel_base > 0.0, "wheel_base", "must be > 0 m");
  require(c.max_yaw_rate > 0.0, "max_yaw_rate", "must be > 0 rad/s");
  require(c.confirm_lag >= 0.0, "confirm_lag", "must be >= 0 s");
  require(c.match_gate > 0.0, "match_gate", "must be > 0 rad");
  require(c.refractory_distance >= 0.0, "refractory_distance", "must be >= 0 m");
  require(c.terminal_range > 0.0, "terminal_range", "must be > 0 m");
  require(c.terminal_half_angle > 0.0, "terminal_half_angle", "must be > 0 rad");
  require(c.turn_rate > 0.0, "turn_rate", "must be > 0 rad/s");
  require(c.safety_distance > 0.0, "safety_distance", "must be > 0 m");
  require(c.robot_radius > 0.0, "robot_radius", "must be > 0 m");
  require(c.path_margin >= 0.0, "path_margin", "must be >= 0 m");
  require(c.path_lookahead > 0.0, "path_lookahead", "must be > 0 m");
  require(c.heading_step > 0.0, "heading_step", "must be > 0 rad");
  require(c.slow_distance > c.terminal_range, "slow_distance", "must exceed terminal_range");
  require(c.min_speed_fraction > 0.0 && c.min_speed_fraction <= 1.0, "min_speed_fraction", "must be in (0, 1]");
  require(c.branch_probability >= 0.0 && c.branch_probability <= 1.0, "branch_probability", "must be in [0, 1]");
}

Detector::Detector(const DetectorConfig& cfg) : cfg_(cfg), rng_(cfg.seed) {
  validate(cfg_);
}

void Detector::set_plan(std::span<const uint8_t> decisions) { plan_.assign(decisions.begin(), decisions.end()); }

double Detector::focus_angle() const {
  return (focus_ >= 0 && focus_ < static_cast<int>(tracks_.size())) ? tracks_[static_cast<size_t>(focus_)].angle : 0.0;
}

uint8_t Detector::decide(DecisionSource& source) {
  if (!plan_.empty()) {
    const uint8_t x = plan_.front();
    plan_.pop_front();
    source = DecisionSource::Plan;
    return x;
  }
  source = DecisionSource::Random;
  return rng_.bernoulli(cfg_.branch_probability) ? 1 : 0;
}

std::vector<double> Detector::maxima_angles(const ProfileView& p) const {
  std::vector<double> a;
  a.reserve(p.maxima.size());
  for (int32_t m : p.maxima) {
    if (m < 0 || static_cast<size_t>(m) >= p.profile.size()) continue;
    a.push_back(p.angle_min + sensor_driver::refine_peak(p.profile, m) * p.angle_increment);
  }
  return a;
}

void Detector::reset_tracks(const std::vector<double>& angles, double stamp, bool focus_ahead) {
  tracks_.clear();
  focus_ = -1;
  for (double a : angles) tracks_.push_back({a, stamp, true});
  if (tracks_.empty()) return;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const double score = focus_ahead ? std::abs(tracks_[i].angle) : -static_cast<double>(i);
    if (score < best) { best = score; focus_ = static_cast<int>(i); }
  }
}

Event Detector::make_event(EventKind kind, uint8_t decision, DecisionSource source, const ProfileView& p) {
  Event e;
  e.seq = next_seq_++;
  e.kind = kind;
  e.decision = decision;
  e.source = source;
  e.stamp = p.stamp;
  e.travel_distance = path_ - path_at_event_;
  e.profile.assign(p.profile.begin(), p.profile.end());
  path_at_event_ = path_;
  had_event_ = true;
  return e;
}

double Detector::clear_heading(const ProfileView& p, double focus) const {
  const double need = cfg_.robot_radius + cfg_.path_margin;
  // A heading h is clear when no beam end point lies ahead along h (0 < along < lookahead)
  // closer than `need` to the straight path.
  auto clear = [&](double h) {
    for (size_t i = 0; i < p.ranges.size(); ++i) {
      const double a = p.angle_min + static_cast<double>(i) * p.angle_increment;
      const double r = p.ranges[i];
      const double along = r * std::cos(a - h);
      const double lateral = std::abs(r * std::sin(a - h));
      if (along > 0.0 && along < cfg_.path_lookahead && lateral < need) return false;
      // Points beside the robot's own position count too (they would be swept by the body).
      if (along <= 0.0 && r < need) return false;
    }
    return true;
  };
  if (clear(focus)) return focus;
  const double half = 0.5 * std::numbers::pi;
  const int steps = static_cast<int>(std::ceil(half / cfg_.heading_step));
  for (int k = 1; k <= 2 * steps; ++k) {
    for (int sgn : {1, -1}) {
      const double h = focus + sgn * k * cfg_.heading_step;
      if (std::abs(h) <= half && clear(h)) return h;
    }
  }
  return focus;
}

Command Detector::steer(const ProfileView& p, double focus) const {
  // The control level heads for the focus maximum along the nearest clear heading.
  const double heading = clear_heading(p, focus);
  // eq. (1): V_dif = k_p * theta_f, as a yaw rate V_dif / wheel_base.
  double yaw_rate = cfg_.k_p * heading / cfg_.wheel_base;
  // Potential-field repulsion: beams closer than the safety distance push away from their side.
  double forward = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = p.angle_min + static_cast<double>(i) * p.angle_increment;
    const double r = std::max(1e-3, static_cast<double>(p.ranges[i]));
    if (r < cfg_.safety_distance) yaw_rate -= cfg_.k_repulse * (1.0 / r - 1.0 / cfg_.safety_distance) * std::sin(a);
    if (std::abs(a) <= cfg_.terminal_half_angle) forward = std::min(forward, r);
  }
  yaw_rate = std::clamp(yaw_rate, -cfg_.max_yaw_rate, cfg_.max_yaw_rate);
  // Slow down linearly from slow_distance to terminal_range (forward range), and in sharp
  // turns: a tight turn sweeps less of the space beside the robot, which the arc cannot see.
  double frac = 1.0;
  if (forward < cfg_.slow_distance)
    frac = std::clamp((forward - cfg_.terminal_range) / (cfg_.slow_distance - cfg_.terminal_range),
                      cfg_.min_speed_fraction, 1.0);
  frac = std::min(frac, std::max(cfg_.min_speed_fraction, std::cos(std::min(std::abs(heading), 0.5 * std::numbers::pi))));
  return {cfg_.speed * frac, yaw_rate};
}

StepResult Detector::step(const ProfileView& p, const Odometry& odom) {
  StepResult out;
  const std::vector<double> angles = maxima_angles(p);

  double dyaw = 0.0;
  if (initialised_) {
    dyaw = wrap(odom.yaw - last_odom_.yaw);
    path_ += std::hypot(odom.x - last_odom_.x, odom.y - last_odom_.y);
  }
  last_odom_ = odom;

  if (!initialised_) {
    initialised_ = true;
    // Start by heading for the most open direction: the highest maximum.
    tracks_.clear();
    focus_ = -1;
    double best = -1.0;
    for (size_t i = 0; i < angles.size(); ++i) {
      tracks_.push_back({angles[i], p.stamp, true});
      const double h = p.profile[static_cast<size_t>(p.maxima[i])];
      if (h > best) { best = h; focus_ = static_cast<int>(i); }
    }
  }

  // A terminal point's 180 degree turn, in place, counter-clockwise.
  if (turning_) {
    turned_ += std::abs(dyaw);
    if (turned_ >= kPi - cfg_.turn_tolerance) {
      turning_ = false;
      reset_tracks(angles, p.stamp, true);
    } else {
      out.command = {0.0, cfg_.turn_rate};
      return out;
    }
  }

  // Track the maxima: previous angles moved by the robot's own rotation, matched greedily by
  // angular distance within the gate.
  std::vector<int> match(angles.size(), -1);
  {
    struct Pair { double d; size_t cur; size_t prev; };
    std::vector<Pair> pairs;
    for (size_t c = 0; c < angles.size(); ++c)
      for (size_t q = 0; q < tracks_.size(); ++q) {
        const double d = std::abs(wrap(angles[c] - (tracks_[q].angle - dyaw)));
        if (d <= cfg_.match_gate) pairs.push_back({d, c, q});
      }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      return a.d < b.d || (a.d == b.d && (a.cur < b.cur || (a.cur == b.cur && a.prev < b.prev)));
    });
    std::vector<bool> prev_used(tracks_.size(), false);
    for (const Pair& pr : pairs) {
      if (match[pr.cur] >= 0 || prev_used[pr.prev]) continue;
      match[pr.cur] = static_cast<int>(pr.prev);
      prev_used[pr.prev] = true;
    }
  }
  const bool refractory = had_event_ && (path_ - path_at_event_) < cfg_.refractory_distance;
  const double predicted_focus = focus_ >= 0 ? tracks_[static_cast<size_t>(focus_)].angle - dyaw : 0.0;
  std::vector<Track> next;
  next.reserve(angles.size());
  int next_focus = -1;
  for (size_t c = 0; c < angles.size(); ++c) {
    if (match[c] >= 0) {
      Track t = tracks_[static_cast<size_t>(match[c])];
      t.angle = angles[c];
      if (refractory) t.known = true;
      if (match[c] == focus_) next_focus = static_cast<int>(c);
      next.push_back(t);
    } else {
      next.push_back({angles[c], p.stamp, refractory});
    }
  }
  if (next_focus < 0 && !next.empty()) {
    // The focus maximum vanished (merged or out of the arc): take the one nearest to where it was.
    double best = std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < next.size(); ++c) {
      const double d = std::abs(wrap(next[c].angle - predicted_focus));
      if (d < best) { best = d; next_focus = static_cast<int>(c); }
    }
  }
  tracks_ = std::move(next);
  focus_ = next_focus;
  if (focus_ >= 0) tracks_[static_cast<size_t>(focus_)].known = true;

  // Terminal point: a concave dead end straight ahead.
  double forward = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = p.angle_min + static_cast<double>(i) * p.angle_increment;
    if (std::abs(a) <= cfg_.terminal_half_angle) forward = std::min(forward, static_cast<double>(p.ranges[i]));
  }
  if (forward < cfg_.terminal_range) {
    // A terminal point is a step of the plan too (its entry has no effect): the planner's
    // cascade counts every event, the ones at dead ends included.
    if (cfg_.plan_steps_terminals && !plan_.empty()) plan_.pop_front();
    out.event = make_event(EventKind::Terminal, 0, DecisionSource::None, p);
    turning_ = true;
    turned_ = 0.0;
    out.command = {0.0, cfg_.turn_rate};
    return out;
  }

  // Branch: new maxima that persisted for Delta T. With several at once, the right-most
  // (smallest angle) or the left-most is the new branch; the others are given up.
  int chosen = -1;
  for (size_t c = 0; c < tracks_.size(); ++c) {
    Track& t = tracks_[c];
    if (t.known || p.stamp - t.born + 1e-9 < cfg_.confirm_lag) continue;
    if (chosen < 0 || (cfg_.prefer_rightmost ? t.angle < tracks_[static_cast<size_t>(chosen)].angle
                                             : t.angle > tracks_[static_cast<size_t>(chosen)].angle))
      chosen = static_cast<int>(c);
  }
  if (chosen >= 0) {
    for (Track& t : tracks_) t.known = true;  // pending ones too: one decision per branch point
    DecisionSource source = DecisionSource::Random;
    const uint8_t x = decide(source);
    if (x == 1) focus_ = chosen;
    out.event = make_event(EventKind::Branch, x, source, p);
  }

  out.command = steer(p, focus_ >= 0 ? tracks_[static_cast<size_t>(focus_)].angle : 0.0);
  return out;
}

}  // namespace situated::branch_detector
