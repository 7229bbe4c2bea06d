#pragma once
// Pairs each range profile with the odometry of its time, apart from DDS. The world simulator
// publishes a scan's odometry before the scan, with the same stamp; a ROS 2 robot publishes
// /odom at a rate of its own. In lock-step a profile waits up to odom_wait for its odometry,
// then goes with the latest; in real time it goes with the latest at once (or waits while there
// is none yet). Profiles leave in the order they came. Times are seconds of a steady clock.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "situated/branch_detector/detector.hpp"

namespace situated::branch_detector {

// A copy of the parts of a profile the detector needs, so it can wait for its odometry.
struct PendingProfile {
  std::string frame;
  double stamp = 0.0;                          // s, the scan's stamp
  double angle_min = 0.0, angle_increment = 0.0;  // rad
  std::vector<float> ranges, profile;          // m
  std::vector<int32_t> maxima;                 // indices into profile
};

struct PairingConfig {
  bool lockstep = false;
  double odom_wait = 2.0;   // s, lock-step: how long a profile waits for odometry of its time
  size_t odom_history = 256;  // odometry messages kept
};

struct Paired {
  PendingProfile profile;
  Odometry odom;            // of the profile's stamp, else the latest (or none: all zero)
  bool exact = true;        // the odometry has the profile's stamp
  double waited = 0.0;      // s, how long the profile waited when it went without (lock-step)
};

class Pairing {
 public:
  explicit Pairing(const PairingConfig& cfg) : cfg_(cfg) {}

  void add_odom(double stamp, const Odometry& o);
  void add_profile(PendingProfile p, double now);
  // The profiles that can go now, in order, each with its odometry.
  std::vector<Paired> ready(double now);
  size_t pending() const { return pending_.size(); }

 private:
  struct StampedOdom {
    double stamp;
    Odometry odom;
  };
  const StampedOdom* find(double stamp) const;

  PairingConfig cfg_;
  std::deque<StampedOdom> odoms_;
  std::deque<PendingProfile> pending_;
  double pending_since_ = 0.0;  // s, when the front profile began to wait
};

}  // namespace situated::branch_detector
