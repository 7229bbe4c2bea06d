#pragma once
// The simulated YAMABICO: a differential-drive disc robot with the paper's range finder
// (section 3: 24 beams over a 160 degree frontal arc, 0.2 to 5.0 m, one scan per 150 ms).
// The constant model (SimConfig + the world's static map) is kept apart from the mutable state;
// step() advances one sensor period, in control ticks of `substep` at which the base tracks its
// motion set-point (situated/core/motion.hpp). No DDS, no logging.
#include <cstdint>
#include <numbers>
#include <vector>

#include "situated/core/motion.hpp"
#include "situated/core/random.hpp"
#include "situated/geometry/world.hpp"

namespace situated::world_simulator {

struct RobotConfig {
  double radius = 0.18;           // m, the robot is a disc of this radius
  double wheel_base = 0.3;        // m, distance between the wheels
  double max_wheel_speed = 0.6;   // m/s, commands beyond are saturated per wheel
};

struct RangeFinderConfig {
  int beams = 24;                 // paper: 24 directions
  double arc = 160.0 * std::numbers::pi / 180.0;  // rad, paper: 160 degrees, centred on the heading
  double range_min = 0.2;         // m, paper: 0.2 m; closer returns read -inf (REP 117)
  double range_max = 5.0;         // m, paper: 5.0 m; no return reads +inf
  double period = 0.15;           // s, paper: one scan per 150 ms
  double noise_sigma = 0.0;       // m, additive Gaussian noise per beam
  double noise_proportional = 0.0;  // fraction of the range, Gaussian noise proportional to it
  double dropout_probability = 0.0; // per beam, the reading is NaN (invalid)
};

struct SimConfig {
  RobotConfig robot;
  RangeFinderConfig range_finder;
  double slip_sigma = 0.0;        // fraction, per-wheel Gaussian error of the encoders per period
  double substep = 0.01;          // s, control tick of the base: integration, set-point tracking, collision check
  uint64_t seed = 1;              // seeds every noise source
};
SimConfig default_sim_config();
void validate(const SimConfig& cfg);  // throws std::invalid_argument naming the field

struct SimState {
  geometry::Pose2 pose;           // true pose, world frame
  geometry::Pose2 odom;           // wheel-odometry pose, odom frame (starts at 0, 0, 0)
  MotionSetpoint setpoint;        // the base's current set-point
  MotionProgress progress;        // what the base did since it was given (from its encoders)
  double linear = 0.0;            // m/s, actual velocity over the last period
  double angular = 0.0;           // rad/s
  double time = 0.0;              // s, simulated time
  uint64_t steps = 0;             // periods simulated
  uint32_t collisions = 0;        // times the motion was blocked (onsets)
  bool blocked = false;           // the last sub-step was blocked
  double path = 0.0;              // m, true path length
  Rng rng{1};
};
SimState initial_state(const SimConfig& cfg, const geometry::Pose2& start);

struct StepReport {
  bool collided = false;          // a new collision began during this period
  geometry::Pose2 collision_pose; // where
};

// A plain twist, held until the next command (the set-point with no heading term).
void set_command(SimState& s, double linear, double angular);
// A set-point the base tracks at every control tick; non-finite speeds or gains stop the robot.
void set_setpoint(SimState& s, const MotionSetpoint& sp);
// Advances one range-finder period: moves the robot, never into a wall.
StepReport step(const SimConfig& cfg, const geometry::World& world, SimState& s);
// The range finder's reading at the current pose (REP 117 encoding), noise drawn from s.rng.
std::vector<float> scan(const SimConfig& cfg, const geometry::World& world, SimState& s);
// Beam directions relative to the heading, right-most first.
double beam_angle(const RangeFinderConfig& rf, int i);

}  // namespace situated::world_simulator
