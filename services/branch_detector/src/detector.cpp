#include "situated/branch_detector/detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "situated/sensor_driver/range_profile.hpp"

namespace situated::branch_detector {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kMinExpectedSpeed = 0.02;  // m/s, below it no progress is expected, so none is missed
constexpr double kStillPath = 1e-4;         // m, less path than this since the last scan is standing still
constexpr size_t kMaxCorners = 4096;        // occluding corners remembered at most (odometry jitter)

double wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

// Direction of beam i, rad, robot frame.
double beam_angle(const ProfileView& p, std::ptrdiff_t i) {
  return p.angle_min + static_cast<double>(i) * p.angle_increment;
}

// The end point of beam i in the robot frame.
std::array<double, 2> end_point(const ProfileView& p, int i) {
  const double a = beam_angle(p, i), r = p.ranges[static_cast<size_t>(i)];
  return {r * std::cos(a), r * std::sin(a)};
}

// An occlusion edge from beam `near` to its neighbour `far`: far's end point lies at least `gap`
// beyond the point where the wall line through near's and `behind`'s end points meets far's ray
// (or the line never meets it ahead). A concave corner's far beam meets the other wall before
// that line, and a grazing wall's meets the line itself.
bool occlusion_edge(const ProfileView& p, int behind, int near, int far, double gap) {
  const int n = static_cast<int>(p.ranges.size());
  if (behind < 0 || behind >= n) return false;
  if (p.ranges[static_cast<size_t>(far)] - p.ranges[static_cast<size_t>(near)] < gap) return false;
  const auto b = end_point(p, behind), q = end_point(p, near);
  const double a = beam_angle(p, far);
  const double ux = std::cos(a), uy = std::sin(a), dx = q[0] - b[0], dy = q[1] - b[1];
  // The ray t * u meets the line b + s * d at t = cross(b, d) / cross(u, d).
  const double den = ux * dy - uy * dx;
  const double t = std::abs(den) > 1e-9 ? (b[0] * dy - b[1] * dx) / den : -1.0;
  return t <= 0.0 || p.ranges[static_cast<size_t>(far)] > t + gap;
}

// Every occlusion edge of a scan, both ways between each two neighbouring beams (near j, far
// j + 1, then near j + 1, far j).
std::vector<OcclusionEdge> occlusion_edges(const ProfileView& p, double gap) {
  std::vector<OcclusionEdge> edges;
  for (int j = 0; j + 1 < static_cast<int>(p.ranges.size()); ++j) {
    if (occlusion_edge(p, j - 1, j, j + 1, gap)) edges.push_back({j, j});
    if (occlusion_edge(p, j + 2, j + 1, j, gap)) edges.push_back({j, j + 1});
  }
  return edges;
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
  require(c.terminal_refractory >= 0.0, "terminal_refractory", "must be >= 0 m");
  require(c.turning_gate > 0.0, "turning_gate", "must be > 0 rad");
  require(c.focus_tie >= 0.0, "focus_tie", "must be >= 0 rad");
  require(c.side_tie >= 0.0, "side_tie", "must be >= 0 rad");
  require(c.opening_gap >= 0.0 && std::isfinite(c.opening_gap), "opening_gap", "must be >= 0 m");
  require(c.opening_memory >= 0.0 && std::isfinite(c.opening_memory), "opening_memory", "must be >= 0 m");
  require(c.terminal_range > 0.0, "terminal_range", "must be > 0 m");
  require(c.terminal_half_angle > 0.0, "terminal_half_angle", "must be > 0 rad");
  require(c.turn_rate > 0.0, "turn_rate", "must be > 0 rad/s");
  require(c.wall_fit_half_angle > 0.0, "wall_fit_half_angle", "must be > 0 rad");
  require(c.max_wall_skew >= 0.0 && c.max_wall_skew < 0.5 * kPi, "max_wall_skew", "must be in [0, pi/2) rad");
  require(c.safety_distance > 0.0, "safety_distance", "must be > 0 m");
  require(c.robot_radius > 0.0, "robot_radius", "must be > 0 m");
  require(c.path_margin >= 0.0, "path_margin", "must be >= 0 m");
  require(c.path_lookahead > 0.0, "path_lookahead", "must be > 0 m");
  require(c.heading_step > 0.0, "heading_step", "must be > 0 rad");
  require(c.slow_distance > c.terminal_range, "slow_distance", "must exceed terminal_range");
  require(c.min_speed_fraction > 0.0 && c.min_speed_fraction <= 1.0, "min_speed_fraction", "must be in (0, 1]");
  require(c.branch_probability >= 0.0 && c.branch_probability <= 1.0, "branch_probability", "must be in [0, 1]");
  require(c.terminal_overshoot >= 0.0 && c.terminal_overshoot < c.terminal_range, "terminal_overshoot",
          "must be in [0, terminal_range) m");
  require(c.centring_range >= 0.0, "centring_range", "must be >= 0 m");
  require(std::isfinite(c.k_centre) && c.k_centre >= 0.0, "k_centre", "must be >= 0 rad");
  require(c.contact_distance >= 0.0, "contact_distance", "must be >= 0 m");
  require(c.stall_scans >= 1, "stall_scans", "must be >= 1");
  require(c.stall_fraction >= 0.0 && c.stall_fraction < 1.0, "stall_fraction", "must be in [0, 1)");
  require(c.backoff_distance >= 0.0, "backoff_distance", "must be >= 0 m");
  require(c.backoff_speed > 0.0, "backoff_speed", "must be > 0 m/s");
  require(c.recovery_turn >= 0.0 && c.recovery_turn <= kPi, "recovery_turn", "must be in [0, pi] rad");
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

void Detector::remember_corners(const std::vector<OcclusionEdge>& edges, const ProfileView& p, const Odometry& odom) {
  // A robot that has not moved (held at an event) sees the corners it has already seen.
  if (!corners_.empty() && path_ - corners_.back().path < kStillPath) return;
  const double c = std::cos(odom.yaw), s = std::sin(odom.yaw);
  for (const OcclusionEdge& e : edges) {
    const auto q = end_point(p, e.near);
    corners_.push_back({odom.x + c * q[0] - s * q[1], odom.y + s * q[0] + c * q[1], path_});
  }
  while (!corners_.empty() && (path_ - corners_.front().path > cfg_.opening_memory || corners_.size() > kMaxCorners))
    corners_.pop_front();
}

bool Detector::is_opening(const std::vector<OcclusionEdge>& edges, const ProfileView& p, int32_t peak,
                          const Odometry& odom) const {
  const int n = static_cast<int>(p.profile.size());
  // The maximum's basin: down the profile on both sides to its cols.
  int lo = peak, hi = peak;
  while (lo > 0 && p.profile[static_cast<size_t>(lo - 1)] <= p.profile[static_cast<size_t>(lo)]) --lo;
  while (hi + 1 < n && p.profile[static_cast<size_t>(hi + 1)] <= p.profile[static_cast<size_t>(hi)]) ++hi;
  for (const OcclusionEdge& e : edges)
    if (e.pair >= lo && e.pair < hi) return true;
  if (lo > 0 && hi < n - 1) return false;
  // A basin that runs out of the arc: an occluding corner seen before, from other poses, that
  // now lies beyond the arc's end on that side.
  const double right_end = beam_angle(p, 0), left_end = beam_angle(p, n - 1);
  for (const Corner& k : corners_) {
    const double bearing = wrap(std::atan2(k.y - odom.y, k.x - odom.x) - odom.yaw);
    if ((lo == 0 && bearing < right_end) || (hi == n - 1 && bearing > left_end)) return true;
  }
  return false;
}

void Detector::mark_openings(const ProfileView& p, const Odometry& odom) {
  if (cfg_.opening_gap <= 0.0) return;
  // Without the ranges beside the profile there is nothing to judge by: every maximum counts.
  const bool judged = p.ranges.size() == p.profile.size();
  const std::vector<OcclusionEdge> edges = judged ? occlusion_edges(p, cfg_.opening_gap) : std::vector<OcclusionEdge>{};
  if (judged) remember_corners(edges, p, odom);
  size_t c = 0;  // tracks_ follow the valid maxima in order (match_tracks)
  for (int32_t m : p.maxima) {
    if (m < 0 || static_cast<size_t>(m) >= p.profile.size()) continue;
    if (c >= tracks_.size()) break;
    Track& t = tracks_[c++];
    if (!t.known && !t.opening) t.opening = !judged || is_opening(edges, p, m, odom);
  }
}

void Detector::reset_tracks(const std::vector<double>& angles, bool focus_ahead) {
  tracks_.clear();
  focus_ = -1;
  for (double a : angles) tracks_.push_back({a, path_, last_stamp_, true});
  if (tracks_.empty()) return;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const double score = focus_ahead ? std::abs(tracks_[i].angle) : -static_cast<double>(i);
    if (score < best) { best = score; focus_ = static_cast<int>(i); }
  }
  if (!focus_ahead) return;
  // Maxima about equally far off the heading (the two arms of a T seen from its stem) are a
  // tie, won by the preferred side, so the choice does not flip with a hair of heading.
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (std::abs(tracks_[i].angle) > best + cfg_.focus_tie) continue;
    const double a = tracks_[i].angle, f = tracks_[static_cast<size_t>(focus_)].angle;
    if (cfg_.prefer_rightmost ? a < f : a > f) focus_ = static_cast<int>(i);
  }
}

Event Detector::make_event(EventKind kind, uint8_t decision, DecisionSource source, const ProfileView& p,
                           double place) {
  Event e;
  e.seq = next_seq_++;
  e.kind = kind;
  e.decision = decision;
  e.source = source;
  e.stamp = p.stamp;
  e.travel_distance = place - path_at_event_;
  e.profile.assign(p.profile.begin(), p.profile.end());
  path_at_event_ = place;
  had_event_ = true;
  last_terminal_ = kind == EventKind::Terminal;
  return e;
}

double Detector::clear_heading(const ProfileView& p, double focus) const {
  const double need = cfg_.robot_radius + cfg_.path_margin;
  // A heading h is clear when no beam end point lies ahead along h (0 < along < lookahead)
  // closer than `need` to the straight path.
  auto clear = [&](double h) {
    for (size_t i = 0; i < p.ranges.size(); ++i) {
      const double a = beam_angle(p, i);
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

double Detector::forward_range(const ProfileView& p) const {
  double forward = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = beam_angle(p, i);
    if (std::abs(a) <= cfg_.terminal_half_angle) forward = std::min(forward, static_cast<double>(p.ranges[i]));
  }
  return forward;
}

MotionSetpoint Detector::steer(const ProfileView& p, double focus) const {
  // The control level heads for the focus maximum along the nearest clear heading.
  double heading = clear_heading(p, focus);
  const double forward = std::max(1e-3, forward_range(p));
  double left = std::numeric_limits<double>::infinity(), right = left;
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = beam_angle(p, i);
    const double r = std::max(1e-3, static_cast<double>(p.ranges[i]));
    // Lateral distance of the walls beside the robot (beams more than 60 degrees off the heading).
    if (std::abs(a) >= kPi / 3.0) (a > 0.0 ? left : right) = std::min(a > 0.0 ? left : right, r * std::abs(std::sin(a)));
  }
  // Corridor keeping: lean toward the middle where both walls are near.
  if (left < cfg_.centring_range && right < cfg_.centring_range)
    heading += cfg_.k_centre * (left - right) / (left + right);
  // eq. (1): V_dif = k_p * theta_f, as a yaw rate V_dif / wheel_base: tracked by the base, or
  // held until the next scan.
  double yaw_rate = cfg_.base_tracking ? 0.0 : cfg_.k_p * heading / cfg_.wheel_base;
  // Potential-field repulsion: beams closer than the safety distance push away from their side.
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = beam_angle(p, i);
    const double r = std::max(1e-3, static_cast<double>(p.ranges[i]));
    if (r < cfg_.safety_distance) yaw_rate -= cfg_.k_repulse * (1.0 / r - 1.0 / cfg_.safety_distance) * std::sin(a);
  }
  MotionSetpoint sp;
  if (cfg_.base_tracking) {
    sp.heading = heading;
    sp.yaw_gain = cfg_.k_p / cfg_.wheel_base;
    sp.angular = yaw_rate;
    sp.max_yaw_rate = cfg_.max_yaw_rate;
  } else {
    sp.angular = std::clamp(yaw_rate, -cfg_.max_yaw_rate, cfg_.max_yaw_rate);
  }
  // Slow down linearly from slow_distance to terminal_range (forward range), and in sharp
  // turns: a tight turn sweeps less of the space beside the robot, which the arc cannot see.
  double frac = 1.0;
  if (forward < cfg_.slow_distance)
    frac = std::clamp((forward - cfg_.terminal_range) / (cfg_.slow_distance - cfg_.terminal_range),
                      cfg_.min_speed_fraction, 1.0);
  frac = std::min(frac, std::max(cfg_.min_speed_fraction, std::cos(std::min(std::abs(heading), 0.5 * kPi))));
  sp.linear = cfg_.speed * frac;
  // The approach to a dead end ends just inside the terminal range, wherever the scan falls.
  if (cfg_.base_tracking && std::isfinite(forward)) sp.stop_after = std::max(0.0, forward - cfg_.terminal_range + cfg_.terminal_overshoot);
  return sp;
}

double Detector::wall_skew(const ProfileView& p) const {
  // Least-squares line through the end wall's beam end points (robot frame): its normal's angle.
  double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  int n = 0;
  for (size_t i = 0; i < p.ranges.size(); ++i) {
    const double a = beam_angle(p, i);
    const double r = p.ranges[i];
    if (std::abs(a) > cfg_.wall_fit_half_angle || !std::isfinite(r)) continue;
    const double x = r * std::cos(a), y = r * std::sin(a);
    sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
    ++n;
  }
  if (n < 3) return 0.0;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  // The normal is the direction of least spread: half the angle of the principal axis, plus pi/2.
  const double normal = 0.5 * std::atan2(2.0 * cxy, cxx - cyy) + 0.5 * kPi;
  double skew = wrap(normal);
  if (std::abs(skew) > 0.5 * kPi) skew = wrap(skew + kPi);  // the normal toward the wall
  return std::abs(skew) <= cfg_.max_wall_skew ? skew : 0.0;
}

void Detector::match_tracks(const std::vector<double>& angles, double dyaw, double stamp) {
  // Previous angles moved by the robot's own rotation, matched greedily by angular distance
  // within the gate.
  std::vector<int> match(angles.size(), -1);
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
  // A new maximum was born between the scan that did not see it and this one: midway (or, at
  // the scan, without interpolation).
  const double born = cfg_.interpolate_events ? 0.5 * (last_path_ + path_) : path_;
  // It is absorbed when born within the refractory distance of the last event's place.
  const double refractory = last_terminal_ ? cfg_.terminal_refractory : cfg_.refractory_distance;
  const bool turning = focus_ >= 0 && std::abs(tracks_[static_cast<size_t>(focus_)].angle - dyaw) > cfg_.turning_gate;
  const bool absorbed = (had_event_ && born - path_at_event_ < refractory) || turning;
  const double predicted_focus = focus_ >= 0 ? tracks_[static_cast<size_t>(focus_)].angle - dyaw : 0.0;
  std::vector<Track> next;
  next.reserve(angles.size());
  int next_focus = -1;
  for (size_t c = 0; c < angles.size(); ++c) {
    if (match[c] >= 0) {
      Track t = tracks_[static_cast<size_t>(match[c])];
      t.angle = angles[c];
      if (match[c] == focus_) next_focus = static_cast<int>(c);
      next.push_back(t);
    } else {
      next.push_back({angles[c], born, stamp, absorbed});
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
}

std::optional<StepResult> Detector::recover(const ProfileView& p, const Odometry& odom, double dyaw,
                                            const std::vector<double>& angles) {
  StepResult out;
  if (recovery_ == Recovery::None) {
    // A contact: a beam shorter than contact_distance, or the base not moving as commanded.
    double nearest = std::numeric_limits<double>::infinity(), side = 0.0;
    for (size_t i = 0; i < p.ranges.size(); ++i) {
      const double a = beam_angle(p, i);
      if (p.ranges[i] < nearest) { nearest = p.ranges[i]; side = a; }
    }
    // The speed the last set-point asked for over the scan interval, its stop included.
    const double dt = p.stamp - last_stamp_;
    const double expected = dt > 0.0 ? std::min(commanded_, commanded_stop_ / dt) : 0.0;
    const bool stalled_now = std::isfinite(odom.linear) && expected > kMinExpectedSpeed &&
                             odom.linear < cfg_.stall_fraction * expected;
    stalled_ = stalled_now ? stalled_ + 1 : 0;
    if (nearest >= cfg_.contact_distance && stalled_ < cfg_.stall_scans) return std::nullopt;
    recovery_ = Recovery::Backing;
    recovery_done_ = 0.0;
    // Turn away from the side of the nearest beam (to the left when it is straight ahead).
    recovery_turn_ = side > 0.0 ? -cfg_.recovery_turn : cfg_.recovery_turn;
    stalled_ = 0;
    ++recoveries_;
  } else if (recovery_ == Recovery::Backing) {
    recovery_done_ += std::hypot(odom.x - last_odom_.x, odom.y - last_odom_.y);
    if (recovery_done_ >= cfg_.backoff_distance - 1e-9) {
      recovery_ = Recovery::Turning;
      recovery_done_ = 0.0;
    }
  } else {
    recovery_done_ += std::abs(dyaw);
    if (recovery_done_ >= std::abs(recovery_turn_) - cfg_.turn_tolerance) {
      recovery_ = Recovery::None;
      commanded_ = 0.0;
      reset_tracks(angles, true);
      return std::nullopt;
    }
  }
  if (recovery_ == Recovery::Backing) {
    out.command.linear = -cfg_.backoff_speed;
    out.command.stop_after = std::max(0.0, cfg_.backoff_distance - recovery_done_);
  } else {
    out.command.angular = std::copysign(cfg_.turn_rate, recovery_turn_);
    out.command.yaw_limit = std::max(0.0, std::abs(recovery_turn_) - recovery_done_);
  }
  return out;
}

StepResult Detector::step(const ProfileView& p, const Odometry& odom) {
  StepResult out;
  const std::vector<double> angles = maxima_angles(p);

  double dyaw = 0.0;
  last_path_ = path_;
  if (initialised_) {
    dyaw = wrap(odom.yaw - last_odom_.yaw);
    path_ += std::hypot(odom.x - last_odom_.x, odom.y - last_odom_.y);
  }

  if (!initialised_) {
    initialised_ = true;
    last_path_ = path_;
    // Start by heading for the most open direction: the highest maximum.
    tracks_.clear();
    focus_ = -1;
    double best = -1.0;
    for (size_t i = 0; i < angles.size(); ++i) {
      tracks_.push_back({angles[i], path_, p.stamp, true});
      const double h = p.profile[static_cast<size_t>(p.maxima[i])];
      if (h > best) { best = h; focus_ = static_cast<int>(i); }
    }
  }

  // A terminal point's 180 degree turn, in place, counter-clockwise; the base ends it exactly.
  if (turning_) {
    turned_ += std::abs(dyaw);
    if (turned_ >= turn_angle_ - cfg_.turn_tolerance) {
      turning_ = false;
      reset_tracks(angles, true);
    } else {
      out.command.angular = cfg_.turn_rate;
      if (cfg_.base_tracking) out.command.yaw_limit = turn_angle_ - turned_;
      last_odom_ = odom;
      last_stamp_ = p.stamp;
      return out;
    }
  }
  if (auto r = recover(p, odom, dyaw, angles)) {
    last_odom_ = odom;
    last_stamp_ = p.stamp;
    commanded_ = 0.0;
    return *r;
  }
  last_odom_ = odom;
  last_stamp_ = p.stamp;

  match_tracks(angles, dyaw, p.stamp);
  mark_openings(p, odom);

  // Terminal point: a concave dead end straight ahead.
  if (forward_range(p) < cfg_.terminal_range) {
    // A terminal point is a step of the plan too (its entry has no effect): the planner's
    // cascade counts every event, the ones at dead ends included.
    if (cfg_.plan_steps_terminals && !plan_.empty()) plan_.pop_front();
    out.event = make_event(EventKind::Terminal, 0, DecisionSource::None, p, path_);
    turning_ = true;
    turned_ = 0.0;
    // Through 180 degrees from the wall it met: the robot leaves along the dead end's axis,
    // however it arrived.
    turn_angle_ = kPi + (cfg_.turn_from_wall ? wall_skew(p) : 0.0);
    commanded_ = 0.0;
    out.command.angular = cfg_.turn_rate;
    if (cfg_.base_tracking) out.command.yaw_limit = turn_angle_;
    return out;
  }

  // Branch: new maxima that persisted for Delta T (as path at the nominal speed). With several
  // at once, the right-most (smallest angle) or the left-most is the new branch; the others are
  // given up. The branch's place is where its Delta T ended, between this scan and the last.
  const double lag = cfg_.confirm_lag * cfg_.speed;
  int chosen = -1;
  for (size_t c = 0; c < tracks_.size(); ++c) {
    Track& t = tracks_[c];
    const bool young = cfg_.interpolate_events ? path_ - t.born + 1e-9 < lag : p.stamp - t.born_stamp + 1e-9 < cfg_.confirm_lag;
    if (t.known || young) continue;
    // No opening by the end of its Delta T: given up.
    if (cfg_.opening_gap > 0.0 && !t.opening) {
      t.known = true;
      continue;
    }
    if (chosen < 0 || (cfg_.prefer_rightmost ? t.angle < tracks_[static_cast<size_t>(chosen)].angle
                                             : t.angle > tracks_[static_cast<size_t>(chosen)].angle))
      chosen = static_cast<int>(c);
  }
  if (chosen >= 0) {
    const double place = cfg_.interpolate_events
                             ? std::clamp(tracks_[static_cast<size_t>(chosen)].born + lag, last_path_, path_)
                             : path_;
    for (Track& t : tracks_) t.known = true;  // pending ones too: one decision per branch point
    DecisionSource source = DecisionSource::Random;
    const uint8_t x = decide(source);
    const double a_new = tracks_[static_cast<size_t>(chosen)].angle;
    const double a_focus = focus_ >= 0 ? tracks_[static_cast<size_t>(focus_)].angle : 0.0;
    if (focus_ >= 0 && std::abs(std::abs(a_new) - std::abs(a_focus)) < cfg_.side_tie) {
      if ((x == 1) == (a_new > a_focus)) focus_ = chosen;  // a fork: x names the side
    } else if (x == 1) {
      focus_ = chosen;
    }
    out.event = make_event(EventKind::Branch, x, source, p, place);
  }

  out.command = steer(p, focus_ >= 0 ? tracks_[static_cast<size_t>(focus_)].angle : 0.0);
  commanded_ = out.command.linear;
  commanded_stop_ = out.command.stop_after;
  return out;
}

}  // namespace situated::branch_detector
