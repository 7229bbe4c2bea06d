#pragma once
// The angular range profile of section 3 of the paper: any laser scan resampled onto the
// frontal arc, cleaned, Gaussian-filtered across beams (R_i) and its local maxima found.
// Pure math: no DDS, no logging.
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace situated::sensor_driver {

struct ProfileConfig {
  int beams = 24;               // N, beams of the profile (paper: 24)
  double arc = 160.0 * std::numbers::pi / 180.0;  // rad, frontal arc covered (paper: 160 degrees)
  double range_min = 0.2;       // m, readings below are clamped up (paper: 0.2 m)
  double range_max = 5.0;       // m, readings above or with no return are clamped down (paper: 5 m)
  double sigma_beams = 1.0;     // beams, standard deviation of the Gaussian filter across beams
  double min_prominence = 0.3;  // m, a local maximum must stand this far above its key col
  // m: two peaks whose heights differ by at most this are a tie, won by the one on the
  // preferred side (it bounds the other's prominence, not the other way round). At a corridor
  // ending in a symmetric T the two corners are such a tie, and without it the side the robot
  // takes is decided by sub-millimetre differences of its approach. 0: plain prominence.
  double tie_margin = 0.2;  // (measured: true-graph transition agreement 0.95 -> 1.0 on t-maze, 0.95 -> 0.98 on paper-room)
  bool tie_prefers_right = true;  // ties go to the right-hand peak (false: the left-hand one)
  // beams: a peak this close to an end of the arc, with no higher peak between it and that end,
  // takes its prominence from the other side alone, as it will once it reaches the end; so a
  // maximum does not vanish for a scan on its way out of (or into) the arc, which the branch
  // detector would take for a new opening. 0: plain prominence.
  int edge_beams = 2;  // (measured: paper-room's true graph 22 nodes / 7 uncertain pairs -> 14 / 1, docs/DEFAULTS.md)
  // How the readings of a scan that fall in one profile beam's sector become the profile
  // (maxima, the branch event's image): false, the nearest; true, their mean (beyond the paper:
  // a scan finer than the profile then moves smoothly with the robot, where the nearest reading
  // jumps when a door frame enters the sector). The ranges (steering, the terminal test) are
  // always the nearest. Only matters for a scan with more beams than the profile.
  bool sector_mean = false;
};
ProfileConfig default_profile_config();

// A scan as any LaserScan carries it (REP 117: +inf no return, -inf too close, NaN invalid).
struct ScanView {
  double angle_min = 0.0;        // rad, direction of ranges[0], counter-clockwise positive
  double angle_increment = 0.0;  // rad
  double range_min = 0.0;        // m, the sensor's own limits
  double range_max = 0.0;        // m
  std::span<const float> ranges;
};

struct Profile {
  double angle_min = 0.0;        // rad, direction of beam 0 (right-most)
  double angle_increment = 0.0;  // rad
  std::vector<float> ranges;     // m, r_i resampled and cleaned
  std::vector<float> profile;    // m, R_i filtered
  std::vector<int32_t> maxima;   // indices of local maxima of R_i with enough prominence, ascending
};

// Throws std::invalid_argument naming the field when the config or the scan is unusable
// (non-positive increment, no beams, arc outside (0, 2 pi], ...).
void validate(const ProfileConfig& cfg);
Profile make_profile(const ScanView& scan, const ProfileConfig& cfg);

// Building blocks, exposed for tests.
// Resamples onto cfg.beams directions over the arc: each output beam is the minimum of the valid
// input readings inside its angular sector (conservative); a sector holding no input beam takes
// the nearest valid reading; one whose readings are all invalid is interpolated from its
// neighbours; clamped to [range_min, range_max].
std::vector<float> resample(const ScanView& scan, const ProfileConfig& cfg);
// Gaussian filter across beams with the kernel renormalised at the ends of the arc.
std::vector<float> gaussian_filter(std::span<const float> r, double sigma_beams);
// Local maxima (plateau centres) whose topographic prominence is at least min_prominence; peaks
// within tie_margin of each other's height are ordered by side (see ProfileConfig).
std::vector<int32_t> local_maxima(std::span<const float> r, double min_prominence, double tie_margin = 0.0,
                                  bool tie_prefers_right = true, int edge_beams = 0);
// Sub-beam position of a maximum by fitting a parabola through it and its neighbours.
double refine_peak(std::span<const float> r, int32_t index);

}  // namespace situated::sensor_driver
