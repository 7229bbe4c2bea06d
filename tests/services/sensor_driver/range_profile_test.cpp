#include "situated/sensor_driver/range_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace sd = situated::sensor_driver;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

sd::ScanView paper_scan(const std::vector<float>& r) {
  const sd::ProfileConfig c;
  sd::ScanView s;
  s.angle_min = -0.5 * c.arc;
  s.angle_increment = c.arc / (c.beams - 1);
  s.range_min = 0.2;
  s.range_max = 5.0;
  s.ranges = r;
  return s;
}
}  // namespace

TEST(Resample, IdentityOnThePapersBeams) {
  std::vector<float> r(24);
  for (int i = 0; i < 24; ++i) r[static_cast<size_t>(i)] = 0.5f + 0.1f * static_cast<float>(i);
  const auto out = sd::resample(paper_scan(r), sd::ProfileConfig{});
  ASSERT_EQ(out.size(), 24u);
  for (size_t i = 0; i < 24; ++i) EXPECT_FLOAT_EQ(out[i], r[i]);
}

TEST(Resample, Rep117ValuesAreMappedAndGapsInterpolated) {
  std::vector<float> r(24, 2.0f);
  r[3] = kInf;    // no return -> range_max
  r[5] = -kInf;   // too close -> range_min
  r[10] = kNaN;   // invalid -> interpolated between neighbours
  r[9] = 1.0f;
  r[11] = 3.0f;
  r[20] = 9.0f;   // beyond the sensor's range_max -> range_max
  const auto out = sd::resample(paper_scan(r), sd::ProfileConfig{});
  EXPECT_FLOAT_EQ(out[3], 5.0f);
  EXPECT_FLOAT_EQ(out[5], 0.2f);
  EXPECT_FLOAT_EQ(out[10], 2.0f);
  EXPECT_FLOAT_EQ(out[20], 5.0f);
}

TEST(Resample, AllInvalidIsOpenSpace) {
  std::vector<float> r(24, kNaN);
  const auto out = sd::resample(paper_scan(r), sd::ProfileConfig{});
  for (float v : out) EXPECT_FLOAT_EQ(v, 5.0f);
}

TEST(Resample, DenseScanTakesTheSectorMinimum) {
  // A 360-beam scan over 360 degrees, like a ROS 2 robot's lidar: a thin pole at +10 degrees.
  std::vector<float> r(360, 4.0f);
  const double inc = 2.0 * std::numbers::pi / 360.0;
  sd::ScanView s;
  s.angle_min = -std::numbers::pi;
  s.angle_increment = inc;
  s.range_min = 0.1;
  s.range_max = 12.0;
  s.ranges = r;
  r[180 + 10] = 1.0f;  // index of +10 degrees
  s.ranges = r;
  const sd::ProfileConfig c;
  const auto out = sd::resample(s, c);
  const double step = c.arc / (c.beams - 1);
  const int j = static_cast<int>(std::lround((10.0 * std::numbers::pi / 180.0 + 0.5 * c.arc) / step));
  EXPECT_FLOAT_EQ(out[static_cast<size_t>(j)], 1.0f);
  EXPECT_FLOAT_EQ(out[0], 4.0f);
}

TEST(Resample, SectorMeanAveragesTheSectorAndMovesSmoothly) {
  // 240 beams over the profile's arc (10 per profile beam); a wall at 1 m on the right half of
  // profile beam 12's sector, open space (4 m) elsewhere.
  const sd::ProfileConfig nearest;
  sd::ProfileConfig mean = nearest;
  mean.sector_mean = true;
  const double step = nearest.arc / (nearest.beams - 1);
  const int n = 240;
  sd::ScanView s;
  s.angle_increment = (nearest.arc + step) / n;
  s.angle_min = -0.5 * (nearest.arc + step) + 0.5 * s.angle_increment;
  s.range_min = 0.1;
  s.range_max = 12.0;
  const double centre = -0.5 * nearest.arc + 12 * step;
  auto ranges_with_edge = [&](double edge) {  // rad: beams below `edge` hit the wall
    std::vector<float> r(n, 4.0f);
    for (int i = 0; i < n; ++i)
      if (s.angle_min + i * s.angle_increment < edge) r[static_cast<size_t>(i)] = 1.0f;
    return r;
  };
  auto view = [&](const std::vector<float>& r) {  // a view: r must outlive it
    sd::ScanView v = s;
    v.ranges = r;
    return v;
  };
  const std::vector<float> half_ranges = ranges_with_edge(centre);
  const sd::ScanView half = view(half_ranges);
  EXPECT_FLOAT_EQ(sd::resample(half, nearest)[12], 1.0f);                   // the nearest reading
  EXPECT_NEAR(sd::resample(half, mean)[12], 0.5 * (1.0 + 4.0), 0.35);       // about half and half
  EXPECT_FLOAT_EQ(sd::resample(half, mean)[20], 4.0f);                      // open space stays
  // The edge moving across the sector changes the mean a little at a time.
  const std::vector<float> first = ranges_with_edge(centre - 0.5 * step);
  double last = sd::resample(view(first), mean)[12];
  for (int k = 1; k <= 10; ++k) {
    const std::vector<float> r = ranges_with_edge(centre - 0.5 * step + 0.1 * k * step);
    const double v = sd::resample(view(r), mean)[12];
    EXPECT_LE(v, last + 1e-6);
    EXPECT_LT(last - v, 0.6) << "step " << k;
    last = v;
  }
  // make_profile: the ranges stay the nearest readings, the profile is filtered from the means.
  const sd::Profile p = sd::make_profile(half, mean);
  EXPECT_FLOAT_EQ(p.ranges[12], 1.0f);
  EXPECT_GT(p.profile[12], 1.5f);
}

TEST(Resample, RejectsEmptyAndZeroIncrement) {
  std::vector<float> none;
  EXPECT_THROW(sd::resample(paper_scan(none), sd::ProfileConfig{}), std::invalid_argument);
  std::vector<float> r(24, 1.0f);
  auto s = paper_scan(r);
  s.angle_increment = 0.0;
  EXPECT_THROW(sd::resample(s, sd::ProfileConfig{}), std::invalid_argument);
}

TEST(GaussianFilter, PreservesConstantsAndMean) {
  std::vector<float> c(24, 3.0f);
  for (float v : sd::gaussian_filter(c, 1.5)) EXPECT_NEAR(v, 3.0f, 1e-5);
  std::vector<float> spike(24, 0.0f);
  spike[12] = 1.0f;
  const auto f = sd::gaussian_filter(spike, 1.0);
  // Interior: weights sum to one, so the spike's mass is preserved, and the result is symmetric.
  EXPECT_NEAR(std::accumulate(f.begin(), f.end(), 0.0), 1.0, 1e-5);
  EXPECT_NEAR(f[11], f[13], 1e-6);
  EXPECT_NEAR(f[12] / f[11], std::exp(0.5), 1e-3);  // exp(-0/2) / exp(-1/2)
}

TEST(GaussianFilter, ZeroSigmaIsIdentity) {
  std::vector<float> r{1, 2, 3, 4};
  const auto f = sd::gaussian_filter(r, 0.0);
  EXPECT_EQ(f, r);
}

TEST(LocalMaxima, FindsPeaksPlateausAndEdges) {
  //                    0    1    2    3    4    5    6    7    8    9
  std::vector<float> r{3.0f, 2.0f, 1.0f, 4.0f, 4.0f, 4.0f, 1.0f, 2.5f, 1.0f, 0.5f};
  const auto m = sd::local_maxima(r, 0.3);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], 0);  // edge maximum: higher than its only neighbour
  EXPECT_EQ(m[1], 4);  // plateau 3..5 -> its centre
  EXPECT_EQ(m[2], 7);
}

TEST(LocalMaxima, ProminenceFiltersSmallBumps) {
  std::vector<float> r{1.0f, 2.0f, 1.9f, 2.05f, 1.0f};
  // The bump at 3 rises 0.15 above the col at 2: filtered at 0.3, kept at 0.1.
  EXPECT_EQ(sd::local_maxima(r, 0.3), (std::vector<int32_t>{3}));
  EXPECT_EQ(sd::local_maxima(r, 0.1), (std::vector<int32_t>{1, 3}));
}

// A peak on its way to the end of the arc: one beam short of the end, the end beam is nearly as
// high, so the col on that side is the end beam and the peak's prominence vanishes (0.1 m);
// at the end it is back (its only side is the inner one). With edge_beams 2 it is judged by its
// inner side alone while it is within 2 beams of the end and no higher peak lies toward it.
TEST(LocalMaxima, EdgeBeamsKeepAPeakOnItsWayOutOfTheArc) {
  std::vector<float> before(24, 1.0f), at_end(24, 1.0f);
  before[5] = at_end[5] = 4.0f;  // a higher peak inside: bounds the other's prominence on its left
  before[21] = 2.0f, before[22] = 3.0f, before[23] = 2.9f;
  at_end[21] = 1.5f, at_end[22] = 2.9f, at_end[23] = 3.0f;
  EXPECT_EQ(sd::local_maxima(before, 0.3), (std::vector<int32_t>{5}));
  EXPECT_EQ(sd::local_maxima(at_end, 0.3), (std::vector<int32_t>{5, 23}));
  EXPECT_EQ(sd::local_maxima(before, 0.3, 0.0, true, 2), (std::vector<int32_t>{5, 22}));
  EXPECT_EQ(sd::local_maxima(at_end, 0.3, 0.0, true, 2), (std::vector<int32_t>{5, 23}));
  // Three beams from the end is beyond edge_beams 2: plain prominence.
  std::vector<float> inside(24, 1.0f);
  inside[5] = 4.0f, inside[20] = 3.0f, inside[21] = 2.95f, inside[22] = 2.9f, inside[23] = 2.85f;
  EXPECT_EQ(sd::local_maxima(inside, 0.3, 0.0, true, 2), (std::vector<int32_t>{5}));
  // The same at the right-hand end (beam 0), mirrored.
  std::vector<float> mirrored(before.rbegin(), before.rend());
  EXPECT_EQ(sd::local_maxima(mirrored, 0.3, 0.0, true, 2), (std::vector<int32_t>{1, 18}));
  // A side bounded by a higher peak is never ignored: the peak between two higher ones keeps
  // its two-sided prominence however near the end.
  std::vector<float> bounded{1.0f, 5.0f, 2.9f, 3.0f, 2.9f, 5.0f, 1.0f};
  EXPECT_EQ(sd::local_maxima(bounded, 0.3, 0.0, true, 2), (std::vector<int32_t>{1, 5}));
}

TEST(LocalMaxima, FlatProfileHasOneMaximumInTheMiddle) {
  std::vector<float> r(24, 5.0f);
  EXPECT_EQ(sd::local_maxima(r, 0.3), (std::vector<int32_t>{11}));
}

TEST(RefinePeak, ParabolaVertex) {
  // y = -(x - 0.25)^2 sampled at -1, 0, 1 around index 5.
  std::vector<float> r(11, -10.0f);
  auto y = [](double x) { return static_cast<float>(-(x - 0.25) * (x - 0.25)); };
  r[4] = y(-1);
  r[5] = y(0);
  r[6] = y(1);
  EXPECT_NEAR(sd::refine_peak(r, 5), 5.25, 1e-5);
  EXPECT_DOUBLE_EQ(sd::refine_peak(r, 0), 0.0);
}

TEST(MakeProfile, CorridorWithOpeningToTheLeft) {
  // Walls at ~1 m on both sides, open ahead and a side opening on the left (beams 18-21).
  std::vector<float> r(24);
  for (int i = 0; i < 24; ++i) {
    const double a = -80.0 + i * 160.0 / 23.0;
    const double ca = std::abs(std::sin(a * std::numbers::pi / 180.0));
    r[static_cast<size_t>(i)] = static_cast<float>(std::min(5.0, 0.5 / std::max(ca, 1e-3)));
  }
  for (int i = 18; i <= 21; ++i) r[static_cast<size_t>(i)] = 4.0f;
  const auto p = sd::make_profile(paper_scan(r), sd::ProfileConfig{});
  ASSERT_EQ(p.profile.size(), 24u);
  ASSERT_EQ(p.maxima.size(), 2u);
  EXPECT_NEAR(p.maxima[0], 11.5, 1.0);  // ahead
  EXPECT_GE(p.maxima[1], 18);           // the opening
  EXPECT_LE(p.maxima[1], 21);
}

TEST(Validate, NamesTheField) {
  sd::ProfileConfig c;
  c.beams = 1;
  try {
    sd::validate(c);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("profile.beams"), std::string::npos);
  }
}

TEST(MakeProfile, TieMarginBreaksANearTieTowardTheChosenSide) {
  // The end of a corridor opening into a symmetric T: two peaks of nearly equal height left and
  // right of a wall ahead; the left one is 1 cm higher, as a sub-centimetre offset makes it.
  std::vector<float> r(24, 1.0f);
  for (int i = 4; i <= 7; ++i) r[static_cast<size_t>(i)] = 3.00f;    // right (negative angles)
  for (int i = 16; i <= 19; ++i) r[static_cast<size_t>(i)] = 3.01f;  // left
  for (int i = 8; i <= 15; ++i) r[static_cast<size_t>(i)] = 2.85f;   // a shallow col between them
  sd::ProfileConfig c;
  c.tie_margin = 0.0;
  const auto plain = sd::make_profile(paper_scan(r), c);
  ASSERT_EQ(plain.maxima.size(), 1u);  // the col is too shallow for two prominent maxima
  EXPECT_GE(plain.maxima[0], 16);      // no tie rule: the higher (left) one
  c.tie_margin = 0.1;
  const auto right = sd::make_profile(paper_scan(r), c);
  ASSERT_EQ(right.maxima.size(), 1u);
  EXPECT_LE(right.maxima[0], 7);       // ties to the right: the right one wins
  EXPECT_EQ(right.profile, plain.profile);  // R_i itself is unchanged
  c.tie_prefers_right = false;
  const auto left = sd::make_profile(paper_scan(r), c);
  ASSERT_EQ(left.maxima.size(), 1u);
  EXPECT_GE(left.maxima[0], 16);
  // A difference beyond the margin is no tie: the higher one wins whatever the side.
  for (int i = 16; i <= 19; ++i) r[static_cast<size_t>(i)] = 3.2f;
  c.tie_prefers_right = true;
  const auto clear = sd::make_profile(paper_scan(r), c);
  ASSERT_EQ(clear.maxima.size(), 1u);
  EXPECT_GE(clear.maxima[0], 16);
}

namespace {
// The prominence rule as first written (scan to the first higher point): the reference the
// peak-by-peak version must agree with when there is no tie margin.
std::vector<int32_t> reference_maxima(const std::vector<float>& r, double min_prominence) {
  constexpr float eps = 1e-4f;
  const int n = static_cast<int>(r.size());
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::abs(r[j + 1] - r[i]) <= eps) ++j;
    if ((i == 0 || r[i - 1] < r[i]) && (j == n - 1 || r[j + 1] < r[j])) runs.emplace_back(i, j);
    i = j + 1;
  }
  std::vector<int32_t> peaks;
  for (const auto& [b, e] : runs) {
    const float h = r[b];
    float lm = h, rm = h;
    bool la = false, ra = false;
    for (int k = b - 1; k >= 0 && r[k] <= h + eps; --k) { lm = std::min(lm, r[k]); la = true; }
    for (int k = e + 1; k < n && r[k] <= h + eps; ++k) { rm = std::min(rm, r[k]); ra = true; }
    const float col = la && ra ? std::max(lm, rm) : la ? lm : ra ? rm : 0.0f;
    if (h - col + eps >= static_cast<float>(min_prominence)) peaks.push_back((b + e) / 2);
  }
  if (peaks.empty() && !runs.empty()) {
    auto best = std::max_element(runs.begin(), runs.end(), [&](const auto& a, const auto& c) { return r[a.first] < r[c.first]; });
    peaks.push_back((best->first + best->second) / 2);
  }
  return peaks;
}
}  // namespace

TEST(LocalMaxima, WithoutATieMarginItIsPlainProminence) {
  uint64_t state = 12345;
  auto next = [&] {  // a small LCG: the same profiles on every run
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<float>((state >> 33) % 5000) / 1000.0f;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<float> r(24);
    for (float& v : r) v = next();
    if (trial % 2 == 0) r = sd::gaussian_filter(r, 1.0);
    for (double prom : {0.0, 0.1, 0.3, 1.0}) ASSERT_EQ(sd::local_maxima(r, prom), reference_maxima(r, prom)) << trial;
  }
}

TEST(Validate, TieMarginMustNotBeNegative) {
  sd::ProfileConfig c;
  c.tie_margin = -0.1;
  EXPECT_THROW(sd::validate(c), std::invalid_argument);
  c.tie_margin = 0.2;
  EXPECT_NO_THROW(sd::validate(c));
}
