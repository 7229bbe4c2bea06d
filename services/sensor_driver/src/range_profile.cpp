#include "situated/sensor_driver/range_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace situated::sensor_driver {

namespace {
// Two readings closer than this are one plateau (m): well below any sensor's resolution.
constexpr float kPlateauEps = 1e-4f;
// Kernel half-width in standard deviations: the Gaussian is below 0.2% beyond it.
constexpr double kKernelHalfWidthSigmas = 3.5;
}  // namespace

ProfileConfig default_profile_config() { return ProfileConfig{}; }

void validate(const ProfileConfig& cfg) {
  if (cfg.beams < 3) throw std::invalid_argument("profile.beams must be >= 3, got " + std::to_string(cfg.beams));
  if (!(cfg.arc > 0.0 && cfg.arc <= 2.0 * std::numbers::pi))
    throw std::invalid_argument("profile.arc must be in (0, 2 pi] rad, got " + std::to_string(cfg.arc));
  if (!(cfg.range_min >= 0.0 && cfg.range_max > cfg.range_min))
    throw std::invalid_argument("profile.range_min/range_max must satisfy 0 <= min < max");
  if (!(cfg.sigma_beams >= 0.0)) throw std::invalid_argument("profile.sigma_beams must be >= 0");
  if (!(cfg.min_prominence >= 0.0)) throw std::invalid_argument("profile.min_prominence must be >= 0");
  if (!(cfg.tie_margin >= 0.0)) throw std::invalid_argument("profile.tie_margin must be >= 0");
  if (cfg.edge_beams < 0) throw std::invalid_argument("profile.edge_beams must be >= 0");
}

std::vector<float> resample(const ScanView& scan, const ProfileConfig& cfg) {
  const int n_in = static_cast<int>(scan.ranges.size());
  if (n_in == 0) throw std::invalid_argument("scan.ranges is empty");
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0)
    throw std::invalid_argument("scan.angle_increment must be finite and non-zero");
  const float lo = static_cast<float>(cfg.range_min);
  const float hi = static_cast<float>(cfg.range_max);
  const float nan = std::numeric_limits<float>::quiet_NaN();

  // REP 117 readings to metres, NaN where invalid.
  auto clean = [&](float r) -> float {
    if (std::isnan(r)) return nan;
    if (r == std::numeric_limits<float>::infinity()) return hi;
    if (r == -std::numeric_limits<float>::infinity()) return lo;
    if (scan.range_max > 0.0 && r > static_cast<float>(scan.range_max)) return hi;
    if (r < static_cast<float>(scan.range_min)) return lo;
    return std::clamp(r, lo, hi);
  };

  const int n = cfg.beams;
  const double step = cfg.arc / (n - 1);
  const double half_sector = 0.5 * step;
  std::vector<float> out(static_cast<size_t>(n), nan);
  for (int j = 0; j < n; ++j) {
    const double a = -0.5 * cfg.arc + j * step;
    // Input indices whose direction lies in [a - half_sector, a + half_sector].
    const double fa = (a - half_sector - scan.angle_min) / scan.angle_increment;
    const double fb = (a + half_sector - scan.angle_min) / scan.angle_increment;
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::min(fa, fb) - 1e-9)));
    const int i1 = std::min(n_in - 1, static_cast<int>(std::floor(std::max(fa, fb) + 1e-9)));
    float best = nan;
    const bool sector_has_beams = i0 <= i1;
    double sum = 0.0;
    int valid = 0;
    for (int i = i0; i <= i1; ++i) {
      const float r = clean(scan.ranges[static_cast<size_t>(i)]);
      if (std::isnan(r)) continue;
      sum += r;
      ++valid;
      if (std::isnan(best) || r < best) best = r;
    }
    if (cfg.sector_mean && valid > 0) best = static_cast<float>(sum / valid);
    if (std::isnan(best) && !sector_has_beams) {
      // A sector narrower than the input's spacing: the nearest valid reading within one sector.
      const int ic = static_cast<int>(std::lround((a - scan.angle_min) / scan.angle_increment));
      const int reach = std::max(1, static_cast<int>(std::ceil(step / std::abs(scan.angle_increment))));
      for (int d = 0; d <= reach && std::isnan(best); ++d) {
        for (int s : {ic - d, ic + d}) {
          if (s < 0 || s >= n_in) continue;
          const float r = clean(scan.ranges[static_cast<size_t>(s)]);
          if (!std::isnan(r)) { best = r; break; }
        }
      }
    }
    out[static_cast<size_t>(j)] = best;
  }
  // Fill the remaining gaps by linear interpolation between valid neighbours.
  int prev = -1;
  for (int j = 0; j <= n; ++j) {
    if (j < n && std::isnan(out[static_cast<size_t>(j)])) continue;
    if (j - prev > 1) {
      for (int k = prev + 1; k < j; ++k) {
        float v;
        if (prev < 0 && j >= n) v = hi;  // nothing valid at all: open space
        else if (prev < 0) v = out[static_cast<size_t>(j)];
        else if (j >= n) v = out[static_cast<size_t>(prev)];
        else {
          const float t = static_cast<float>(k - prev) / static_cast<float>(j - prev);
          v = (1.0f - t) * out[static_cast<size_t>(prev)] + t * out[static_cast<size_t>(j)];
        }
        out[static_cast<size_t>(k)] = v;
      }
    }
    prev = j;
  }
  return out;
}

std::vector<float> gaussian_filter(std::span<const float> r, double sigma_beams) {
  const int n = static_cast<int>(r.size());
  if (sigma_beams <= 0.0) return {r.begin(), r.end()};
  const int half = static_cast<int>(std::ceil(kKernelHalfWidthSigmas * sigma_beams));
  std::vector<double> w(static_cast<size_t>(2 * half + 1));
  for (int k = -half; k <= half; ++k)
    w[static_cast<size_t>(k + half)] = std::exp(-0.5 * (k * k) / (sigma_beams * sigma_beams));
  std::vector<float> out(r.size());
  for (int i = 0; i < n; ++i) {
    // R_i = sum_k w_k r_{i+k} / sum_k w_k over the beams that exist.
    double acc = 0.0, norm = 0.0;
    for (int k = -half; k <= half; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      acc += w[static_cast<size_t>(k + half)] * r[static_cast<size_t>(j)];
      norm += w[static_cast<size_t>(k + half)];
    }
    out[static_cast<size_t>(i)] = static_cast<float>(acc / norm);
  }
  return out;
}

std::vector<int32_t> local_maxima(std::span<const float> r, double min_prominence, double tie_margin,
                                  bool tie_prefers_right, int edge_beams) {
  const int n = static_cast<int>(r.size());
  std::vector<int32_t> peaks;
  std::vector<std::pair<int, int>> runs;  // plateau [begin, end] of each peak
  int i = 0;
  while (i < n) {
    int j = i;
    while (j + 1 < n && std::abs(r[static_cast<size_t>(j + 1)] - r[static_cast<size_t>(i)]) <= kPlateauEps) ++j;
    const bool left_lower = (i == 0) || r[static_cast<size_t>(i - 1)] < r[static_cast<size_t>(i)];
    const bool right_lower = (j == n - 1) || r[static_cast<size_t>(j + 1)] < r[static_cast<size_t>(j)];
    // A run spanning the whole arc is one maximum (a flat profile: straight ahead is as good as any).
    if (left_lower && right_lower) runs.emplace_back(i, j);
    i = j + 1;
  }
  const float margin = static_cast<float>(std::max(0.0, tie_margin));
  // Peak q (index qi in runs) stands above peak p: higher by more than the plateau tolerance, or
  // within the tie margin and on the preferred side (beam 0 is the right-most).
  auto above = [&](size_t qi, size_t pi) {
    const float hq = r[static_cast<size_t>(runs[qi].first)], hp = r[static_cast<size_t>(runs[pi].first)];
    if (margin > 0.0f && std::abs(hq - hp) <= margin) return tie_prefers_right ? qi < pi : qi > pi;
    return hq > hp + kPlateauEps;
  };
  for (size_t pi = 0; pi < runs.size(); ++pi) {
    const auto [b, e] = runs[pi];
    const float h = r[static_cast<size_t>(b)];
    // Topographic prominence: the lowest point between this peak and the nearest peak that
    // stands above it on each side (or the end of the arc); the key col is the higher of the two.
    float left_min = h, right_min = h;
    bool left_any = false, right_any = false;
    size_t stop = 0;
    bool bounded = false;
    for (size_t qi = pi; qi-- > 0;)
      if (above(qi, pi)) { stop = static_cast<size_t>(runs[qi].second); bounded = true; break; }
    for (int k = b - 1; k >= (bounded ? static_cast<int>(stop) + 1 : 0); --k) {
      left_min = std::min(left_min, r[static_cast<size_t>(k)]);
      left_any = true;
    }
    if (!bounded && b <= edge_beams) left_any = false;  // near the arc's end: judged by the other side
    bounded = false;
    for (size_t qi = pi + 1; qi < runs.size(); ++qi)
      if (above(qi, pi)) { stop = static_cast<size_t>(runs[qi].first); bounded = true; break; }
    for (int k = e + 1; k < (bounded ? static_cast<int>(stop) : n); ++k) {
      right_min = std::min(right_min, r[static_cast<size_t>(k)]);
      right_any = true;
    }
    if (!bounded && n - 1 - e <= edge_beams) right_any = false;
    float col;
    if (left_any && right_any) col = std::max(left_min, right_min);
    else if (left_any) col = left_min;
    else if (right_any) col = right_min;
    else col = 0.0f;  // the whole arc is one plateau
    if (h - col + kPlateauEps >= static_cast<float>(min_prominence)) peaks.push_back((b + e) / 2);
  }
  // A nearly flat profile still has somewhere to go: keep its highest plateau.
  if (peaks.empty() && !runs.empty()) {
    const auto best = std::max_element(runs.begin(), runs.end(), [&](const auto& a, const auto& c) {
      return r[static_cast<size_t>(a.first)] < r[static_cast<size_t>(c.first)];
    });
    peaks.push_back((best->first + best->second) / 2);
  }
  return peaks;
}

double refine_peak(std::span<const float> r, int32_t index) {
  const int n = static_cast<int>(r.size());
  if (index <= 0 || index >= n - 1) return index;
  const double y0 = r[static_cast<size_t>(index - 1)];
  const double y1 = r[static_cast<size_t>(index)];
  const double y2 = r[static_cast<size_t>(index + 1)];
  // Vertex of the parabola through (-1, y0), (0, y1), (1, y2).
  const double denom = y0 - 2.0 * y1 + y2;
  if (denom >= -1e-12) return index;  // flat or not concave: keep the plateau centre
  const double off = 0.5 * (y0 - y2) / denom;
  return index + std::clamp(off, -0.5, 0.5);
}

Profile make_profile(const ScanView& scan, const ProfileConfig& cfg) {
  validate(cfg);
  Profile p;
  p.angle_min = -0.5 * cfg.arc;
  p.angle_increment = cfg.arc / (cfg.beams - 1);
  // The ranges (steering, the terminal test) are always the nearest reading of a sector; the
  // profile (maxima, the branch event's image) is filtered from the sector means if asked.
  ProfileConfig nearest = cfg;
  nearest.sector_mean = false;
  p.ranges = resample(scan, nearest);
  p.profile = gaussian_filter(cfg.sector_mean ? resample(scan, cfg) : p.ranges, cfg.sigma_beams);
  p.maxima = local_maxima(p.profile, cfg.min_prominence, cfg.tie_margin, cfg.tie_prefers_right, cfg.edge_beams);
  return p;
}

}  // namespace situated::sensor_driver
