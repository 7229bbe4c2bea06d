#pragma once
// The two-level control of section 3 of the paper, as a pure state machine:
//  - control level: steer toward the focus maximum of the range profile, eq. (1)
//    V_dif = k_p * theta_f, plus a short-range repulsion (the "variant of the potential
//    field method");
//  - navigation level: a new local maximum, confirmed after a lag Delta T, is a branch where
//    the robot stays with its focus (x = 0) or transfers it (x = 1); a concave dead end
//    (forward range below a threshold) is a terminal point where it turns through 180 degrees.
// Each step answers one scan with a motion set-point (situated/core/motion.hpp) that the base
// tracks at its own control rate until the next scan, so the robot's actions do not depend on
// where the scan ticks fall: eq. (1) is carried forward by the yaw turned since the scan, the
// 180 degree turn ends at pi exactly, the approach to a dead end stops at the terminal range, and
// the place of a branch (the birth of its maximum, its Delta T, the refractory distance, the
// travel distance p^l) is interpolated between scans rather than taken at a tick.
// No DDS, no logging: the service feeds it profiles and odometry and publishes what it returns.
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "situated/core/motion.hpp"
#include "situated/core/random.hpp"

namespace situated::branch_detector {

struct DetectorConfig {
  // How the robot acts between scans. false (the paper's body as first built): the command is a
  // twist the base holds until the next scan and every trigger acts at a scan tick. true: the
  // base tracks a set-point at its control rate (eq. (1) carried forward, stops and turns ended
  // exactly), and with interpolate_events branch places are interpolated between scans.
  bool base_tracking = false;
  bool interpolate_events = false;    // births midway between scans, Delta T as path, places between scans
  double speed = 0.3;                 // m/s, forward speed (paper: 0.3 m/s)
  double k_p = 0.3;                   // m/s per rad, eq. (1): V_dif = k_p * theta_f
  double wheel_base = 0.3;            // m, turns V_dif into a yaw rate V_dif / wheel_base
  double max_yaw_rate = 1.5;          // rad/s, limit on the commanded yaw rate
  double confirm_lag = 0.45;          // s, Delta T: a new maximum must persist this long (at `speed`: 0.135 m of path)
  double match_gate = 0.35;           // rad, largest jump of a tracked maximum between scans
  double refractory_distance = 0.5;   // m, travel after a branch during which new maxima are absorbed
  double terminal_refractory = 0.5;   // m, the same after a terminal point's turn (which resets the tracks)
  double turning_gate = 4.0;          // rad, new maxima born while the focus is further off the heading are absorbed (>= pi: never)
  double focus_tie = 0.0;             // rad, after a turn maxima this close to equally far off the heading are a tie, won by the preferred side
  double terminal_range = 0.5;        // m, forward range below which the robot is at a dead end
  double terminal_half_angle = 0.3;   // rad, half-width of the forward cone of the terminal test
  double turn_rate = 1.2;             // rad/s, yaw rate of the 180 degree turn at a terminal point
  double turn_tolerance = 0.05;       // rad, the turn ends this close to its angle
  bool turn_from_wall = false;        // the 180 degree turn is taken from the end wall's normal, not the arrival heading
  double wall_fit_half_angle = 0.45;  // rad, beams of the end wall's line fit
  double max_wall_skew = 0.5;         // rad, a fitted wall more oblique than this is ignored (turn pi)
  bool prefer_rightmost = true;       // with several new maxima at once take the right-most (else left-most)
  // What x names at a branch. The paper: x = 1 transfers the focus to the new maximum, x = 0
  // keeps it. Where the two are about equally far off the heading (a fork: |theta_new| and
  // |theta_focus| within side_tie), which of them the focus was on changes from visit to visit,
  // so there x = 1 takes the left one (the more counter-clockwise) and x = 0 the right one.
  double side_tie = 0.0;              // rad (0: always the paper's transfer; >= pi: always by side)
  // Which new maxima are openings (beyond the paper, which takes every new maximum). An occlusion
  // edge lies between two neighbouring beams where the far one's end point is at least
  // opening_gap beyond the wall line through the near one's end point and its other
  // neighbour's. The near end point is then an occluding corner. The far corner of a room or a
  // bend has no such edge, because its walls are continuous. A side corridor, a T's arm or the
  // space past a wall's end has one. With opening_gap > 0, a new maximum becomes a branch only
  // if, during its Delta T, its basin in the profile (between its cols) showed an edge. A basin
  // that runs out of the arc also counts when an occluding corner seen within the last
  // opening_memory of travel now lies beyond that end of the arc. Otherwise it is given up.
  double opening_gap = 0.3;           // m (0: every new maximum, the paper)
  double opening_memory = 1.0;        // m of travel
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
  double terminal_overshoot = 0.02;   // m, the base stops this far inside the terminal range
  // Corridor keeping (beyond eq. (1)): where walls stand on both sides within centring_range,
  // the heading set-point leans toward the middle by k_centre times the normalised offset.
  double centring_range = 0.0;        // m, lateral distance of a wall that centres the robot (0: off)
  double k_centre = 0.3;              // rad per unit offset (offset = (left - right) / (left + right))
  // Recovery (beyond the paper): after a contact, or when the base reports no progress for
  // stall_scans scans, the robot backs off and turns away from the nearest obstacle.
  double contact_distance = 0.21;     // m, a beam this short is a contact
  int stall_scans = 4;                // scans of measured speed below stall_fraction of the command
  double stall_fraction = 0.2;        // of the commanded speed
  double backoff_distance = 0.15;     // m, backwards path of a recovery
  double backoff_speed = 0.1;         // m/s
  double recovery_turn = 0.8;         // rad, in-place turn away from the nearest obstacle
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
  double linear = std::numeric_limits<double>::quiet_NaN();  // m/s, measured forward speed (NaN: unknown)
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

// An occlusion edge of one scan (see opening_gap): between beams pair and pair + 1, the
// occluding corner at the end of beam near (pair or pair + 1).
struct OcclusionEdge {
  int pair;
  int near;
};

struct StepResult {
  MotionSetpoint command;             // tracked by the base until the next scan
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
  uint32_t recoveries() const { return recoveries_; }
  double focus_angle() const;  // rad, current focus direction (0 if none)
  size_t remembered_corners() const { return corners_.size(); }  // occluding corners (opening_memory)

 private:
  struct Track {
    double angle;       // rad, robot frame
    double born;        // m, odometric path where it was born
    double born_stamp;  // s, scan time of its first sighting
    bool known;         // already accounted for: never becomes a branch
    bool opening = false;  // an occlusion edge was seen for it (opening_gap)
  };
  struct Corner {
    double x, y;        // m, odometric frame
    double path;        // m, odometric path where it was seen
  };
  enum class Recovery : uint8_t { None, Backing, Turning };
  uint8_t decide(DecisionSource& source);
  Event make_event(EventKind kind, uint8_t decision, DecisionSource source, const ProfileView& p, double place);
  std::vector<double> maxima_angles(const ProfileView& p) const;
  void remember_corners(const std::vector<OcclusionEdge>& edges, const ProfileView& p, const Odometry& odom);
  bool is_opening(const std::vector<OcclusionEdge>& edges, const ProfileView& p, int32_t peak,
                  const Odometry& odom) const;
  void mark_openings(const ProfileView& p, const Odometry& odom);
  void reset_tracks(const std::vector<double>& angles, bool focus_ahead);
  void match_tracks(const std::vector<double>& angles, double dyaw, double stamp);
  std::optional<StepResult> recover(const ProfileView& p, const Odometry& odom, double dyaw,
                                    const std::vector<double>& angles);
  MotionSetpoint steer(const ProfileView& p, double focus) const;
  double wall_skew(const ProfileView& p) const;
  double forward_range(const ProfileView& p) const;  // m, nearest range in the terminal cone (inf: none)
 public:
  // The clear heading nearest to `focus`: a straight path of path_lookahead along it keeps
  // robot_radius + path_margin from every beam's end point; `focus` itself if none is clear.
  double clear_heading(const ProfileView& p, double focus) const;
 private:

  DetectorConfig cfg_;
  Rng rng_;
  std::deque<uint8_t> plan_;
  std::vector<Track> tracks_;
  std::deque<Corner> corners_;   // occluding corners of the last opening_memory of travel
  int focus_ = -1;
  bool initialised_ = false;
  bool turning_ = false;
  double turned_ = 0.0;          // rad, yaw accumulated during the current U-turn
  double turn_angle_ = 0.0;      // rad, the whole U-turn (pi, or pi + the end wall's skew)
  Odometry last_odom_{};
  double path_ = 0.0;            // m, odometric path since start
  double last_path_ = 0.0;       // m, at the previous scan
  double path_at_event_ = 0.0;   // m, place of the last event (interpolated for a branch)
  bool had_event_ = false;
  bool last_terminal_ = false;   // the last event was a terminal point
  uint32_t next_seq_ = 0;
  Recovery recovery_ = Recovery::None;
  double recovery_turn_ = 0.0;   // rad, signed turn of the current recovery
  double recovery_done_ = 0.0;   // m or rad, done of the current recovery phase
  int stalled_ = 0;              // consecutive scans without progress
  double commanded_ = 0.0;       // m/s, forward speed of the last set-point
  double commanded_stop_ = 0.0;  // m, its stop_after
  double last_stamp_ = 0.0;      // s, of the previous scan
  uint32_t recoveries_ = 0;
};

}  // namespace situated::branch_detector
