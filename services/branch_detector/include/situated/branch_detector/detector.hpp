#pragma once
// The two-level control of section 3 of the paper, as a pure state machine:
//  - control level: steer toward the focus maximum of the range profile, eq. (1)
//    V_dif = k_p * theta_f, plus a short-range repulsion (the "variant of the potential
//    field method");
//  - navigation level: a new local maximum, confirmed after a lag Delta T, is a branch where
//    the robot stays with its focus (x = 0) or transfers it (x = 1); a concave dead end
//    (forward range below a threshold) is a terminal point where it turns through 180 degrees.
// No DDS, no logging: the service feeds it profiles and odometry and publishes what it returns.
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "situated/core/random.hpp"

namespace situated::branch_detector {

struct DetectorConfig {
  double speed = 0.3;                 // m/s, forward speed (paper: 0.3 m/s)
  double k_p = 0.3;                   // m/s per rad, eq. (1): V_dif = k_p * theta_f
  double wheel_base = 0.3;            // m, turns V_dif into a yaw rate V_dif / wheel_base
  double max_yaw_rate = 1.5;          // rad/s, limit on the commanded yaw rate
  double confirm_lag = 0.45;          // s, Delta T: a new maximum must persist this long
  double match_gate = 0.35;           // rad, largest jump of a tracked maximum between scans
  double refractory_distance = 0.5;   // m, travel after an event during which new maxima are absorbed
  double terminal_range = 0.5;        // m, forward range below which the robot is at a dead end
  double terminal_half_angle = 0.3;   // rad, half-width of the forward cone of the terminal test
  double turn_rate = 1.2;             // rad/s, yaw rate of the 180 degree turn at a terminal point
  double turn_tolerance = 0.05;       // rad, the turn ends this close to pi
  bool prefer_rightmost = true;       // with several new maxima at once take the right-most (else left-most)
  double safety_distance = 0.45;      // m, beams closer than this push the robot away
  double k_repulse = 0.12;            // rad/s per 1/m, gain of that push
  double robot_radius = 0.18;         // m, for the clear-path test of a heading
  double path_margin = 0.08;          // m, extra lateral clearance a heading's path must keep
  double path_lookahead = 0.8;        // m, length of the straight path tested for a heading
  double heading_step = 0.0175;       // rad, resolution of the search for a clear heading (1 deg)
  double slow_distance = 0.7;         // m, below this forward range the speed ramps down
  double min_speed_fraction = 0.3;    // of speed, at the terminal range
  double branch_probability = 0.5;    // p(x = 1) of the random wandering policy
  uint64_t seed = 1;                  // seeds the random policy
  bool plan_steps_terminals = true;   // a terminal point takes (and ignores) the plan's next entry
};
DetectorConfig default_detector_config();
void validate(const DetectorConfig& cfg);  // throws std::invalid_argument naming the field

enum class EventKind : uint8_t { Branch = 0, Terminal = 1 };
enum class DecisionSource : uint8_t { Random = 0, Plan = 1, None = 2 };

// One profile as the sensor driver publishes it.
struct ProfileView {
  double stamp = 0.0;                 // s
  double angle_min = 0.0;             // rad, direction of beam 0
  double angle_increment = 0.0;       // rad
  std::span<const float> ranges;      // m, r_i
  std::span<const float> profile;     // m, R_i
  std::span<const int32_t> maxima;    // indices into profile
};

struct Odometry {
  double x = 0.0, y = 0.0, yaw = 0.0;  // m, m, rad, odometric frame
};

struct Event {
  uint32_t seq = 0;
  EventKind kind = EventKind::Branch;
  uint8_t decision = 0;               // x
  DecisionSource source = DecisionSource::None;
  double stamp = 0.0;                 // s
  double travel_distance = 0.0;       // m, odometric path since the previous event
  std::vector<float> profile;         // m, R_i at the event
};

struct Command {
  double linear = 0.0;                // m/s
  double angular = 0.0;               // rad/s, counter-clockwise positive
};

struct StepResult {
  Command command;
  std::optional<Event> event;
};

class Detector {
 public:
  explicit Detector(const DetectorConfig& cfg);

  // One control cycle: odometry at the profile's time, then the profile.
  StepResult step(const ProfileView& profile, const Odometry& odom);

  // Decisions to take at the next branches, in order, before falling back to the random policy.
  void set_plan(std::span<const uint8_t> decisions);
  size_t plan_remaining() const { return plan_.size(); }

  uint32_t events() const { return next_seq_; }
  bool turning() const { return turning_; }
  double focus_angle() const;  // rad, current focus direction (0 if none)

 private:
  struct Track {
    double angle;       // rad, robot frame
    double born;        // s
    bool known;         // already accounted for: never becomes a branch
  };
  uint8_t decide(DecisionSource& source);
  Event make_event(EventKind kind, uint8_t decision, DecisionSource source, const ProfileView& p);
  std::vector<double> maxima_angles(const ProfileView& p) const;
  void reset_tracks(const std::vector<double>& angles, double stamp, bool focus_ahead);
  Command steer(const ProfileView& p, double focus) const;
 public:
  // The clear heading nearest to `focus`: a straight path of path_lookahead along it keeps
  // robot_radius + path_margin from every beam's end point; `focus` itself if none is clear.
  double clear_heading(const ProfileView& p, double focus) const;
 private:

  DetectorConfig cfg_;
  Rng rng_;
  std::deque<uint8_t> plan_;
  std::vector<Track> tracks_;
  int focus_ = -1;
  bool initialised_ = false;
  bool turning_ = false;
  double turned_ = 0.0;          // rad, yaw accumulated during the current U-turn
  Odometry last_odom_{};
  double path_ = 0.0;            // m, odometric path since start
  double path_at_event_ = 0.0;   // m
  bool had_event_ = false;
  uint32_t next_seq_ = 0;
};

}  // namespace situated::branch_detector
