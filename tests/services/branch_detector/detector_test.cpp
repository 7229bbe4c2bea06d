#include "situated/branch_detector/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace bd = situated::branch_detector;

namespace {
constexpr int kBeams = 24;
constexpr double kArc = 160.0 * std::numbers::pi / 180.0;
constexpr double kInc = kArc / (kBeams - 1);
constexpr double kPeriod = 0.15;

// A synthetic scan: open (3 m) everywhere, the given beams are maxima (4 m), and the forward
// range is `ahead`.
struct Scene {
  std::vector<float> ranges;
  std::vector<float> profile;
  std::vector<int32_t> maxima;
  bd::ProfileView view(double t) const {
    return {t, -0.5 * kArc, kInc, ranges, profile, maxima};
  }
};
Scene scene(std::vector<int32_t> maxima, float ahead = 3.0f) {
  Scene s;
  s.ranges.assign(kBeams, 3.0f);
  s.profile.assign(kBeams, 3.0f);
  for (int i = 9; i <= 14; ++i) s.ranges[static_cast<size_t>(i)] = ahead;
  for (int32_t m : maxima) s.profile[static_cast<size_t>(m)] = 4.0f;
  s.maxima = std::move(maxima);
  return s;
}
double beam_angle(int i) { return -0.5 * kArc + i * kInc; }

bd::DetectorConfig config() {
  bd::DetectorConfig c;
  c.refractory_distance = 0.0;
  return c;
}

struct Runner {
  bd::Detector det;
  double t = 0.0;
  bd::Odometry odom;
  explicit Runner(const bd::DetectorConfig& c) : det(c) {}
  bd::StepResult step(const Scene& s, double forward = 0.045, double dyaw = 0.0) {
    odom.x += forward * std::cos(odom.yaw);
    odom.y += forward * std::sin(odom.yaw);
    odom.yaw += dyaw;
    auto r = det.step(s.view(t), odom);
    t += kPeriod;
    return r;
  }
};
}  // namespace

TEST(Detector, FollowsTheSingleMaximumWithoutEvents) {
  Runner run(config());
  const Scene s = scene({11});
  for (int k = 0; k < 20; ++k) {
    const auto r = run.step(s);
    EXPECT_FALSE(r.event.has_value());
    // Full speed, slightly reduced by the heading (speed * cos(theta_f)).
    EXPECT_NEAR(r.command.linear, 0.3 * std::cos(beam_angle(11)), 1e-12);
    // eq. (1): yaw rate = k_p * theta_f / wheel_base
    EXPECT_NEAR(r.command.angular, 0.3 * beam_angle(11) / 0.3, 1e-9);
  }
}

TEST(Detector, ConfirmsANewMaximumOnlyAfterTheLag) {
  auto cfg = config();
  cfg.confirm_lag = 0.45;  // three scans
  Runner run(cfg);
  run.step(scene({11}));
  const Scene two = scene({11, 20});
  EXPECT_FALSE(run.step(two).event);  // born at this scan
  EXPECT_FALSE(run.step(two).event);  // 0.15 s
  EXPECT_FALSE(run.step(two).event);  // 0.30 s
  const auto r = run.step(two);       // 0.45 s: confirmed
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->kind, bd::EventKind::Branch);
  EXPECT_EQ(r.event->seq, 0u);
  EXPECT_EQ(r.event->source, bd::DecisionSource::Random);
  EXPECT_EQ(r.event->profile.size(), static_cast<size_t>(kBeams));
  // The branch is never reported twice.
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(run.step(two).event);
}

TEST(Detector, AFlickerIsNotABranch) {
  Runner run(config());
  run.step(scene({11}));
  run.step(scene({11, 20}));
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(run.step(scene({11})).event);
}

TEST(Detector, PlannedDecisionsTransferOrKeepTheFocus) {
  Runner run(config());
  std::vector<uint8_t> plan{1, 0};
  run.det.set_plan(plan);
  run.step(scene({11}));
  bd::StepResult r;
  for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({11, 20}));
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->decision, 1);
  EXPECT_EQ(r.event->source, bd::DecisionSource::Plan);
  EXPECT_NEAR(run.det.focus_angle(), beam_angle(20), 1e-9);  // transferred to the new one
  EXPECT_GT(r.command.angular, 0.0);                       // turning left toward it
  // Next branch: x = 0 keeps the focus on beam 20 although a new maximum appears at 3.
  r = {};
  for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({3, 20}));
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->decision, 0);
  EXPECT_NEAR(run.det.focus_angle(), beam_angle(20), 1e-9);
  EXPECT_EQ(run.det.plan_remaining(), 0u);
}

TEST(Detector, SeveralNewMaximaAtOnceTakeTheRightMostOrLeftMost) {
  for (bool rightmost : {true, false}) {
    auto cfg = config();
    cfg.prefer_rightmost = rightmost;
    Runner run(cfg);
    std::vector<uint8_t> plan{1};
    run.det.set_plan(plan);
    run.step(scene({11}));
    bd::StepResult r;
    for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({2, 11, 21}));
    ASSERT_TRUE(r.event);
    EXPECT_NEAR(run.det.focus_angle(), beam_angle(rightmost ? 2 : 21), 1e-9);
    // The other new maximum was given up: no second event.
    for (int k = 0; k < 5; ++k) EXPECT_FALSE(run.step(scene({2, 11, 21})).event);
  }
}

TEST(Detector, TracksMaximaThroughTheRobotsOwnRotation) {
  // The robot turns left by one beam per scan; the maxima move right by one beam: no new ones.
  Runner run(config());
  int a = 14, b = 20;
  run.step(scene({a, b}));
  for (int k = 0; k < 6; ++k) {
    --a;
    --b;
    EXPECT_FALSE(run.step(scene({a, b}), 0.045, kInc).event);
  }
}

TEST(Detector, TerminalPointTurnsThroughPi) {
  Runner run(config());
  run.step(scene({11}));
  const auto r = run.step(scene({11}, 0.4f));  // forward range below 0.5 m
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->kind, bd::EventKind::Terminal);
  EXPECT_EQ(r.event->source, bd::DecisionSource::None);
  EXPECT_TRUE(run.det.turning());
  EXPECT_DOUBLE_EQ(r.command.linear, 0.0);
  EXPECT_GT(r.command.angular, 0.0);
  // Rotate in place at the commanded rate until pi is covered.
  int steps = 0;
  while (run.det.turning() && steps < 100) {
    const auto q = run.step(scene({11}), 0.0, 1.2 * kPeriod);
    if (run.det.turning()) {
      EXPECT_FALSE(q.event);
      EXPECT_DOUBLE_EQ(q.command.linear, 0.0);
    }
    ++steps;
  }
  EXPECT_FALSE(run.det.turning());
  EXPECT_NEAR(steps * 1.2 * kPeriod, std::numbers::pi, 1.2 * kPeriod + 0.05);
}

TEST(Detector, TravelDistanceIsTheOdometricPathSinceTheLastEvent) {
  Runner run(config());
  run.step(scene({11}));
  bd::StepResult r;
  int steps = 0;
  for (; steps < 5 && !r.event; ++steps) r = run.step(scene({11, 20}), 0.05);
  ASSERT_TRUE(r.event);
  EXPECT_NEAR(r.event->travel_distance, 0.05 * steps, 1e-9);
  // Second event: only the path after the first one counts.
  for (int k = 0; k < 10; ++k) run.step(scene({11}), 0.1);
  r = {};
  steps = 0;
  for (; steps < 5 && !r.event; ++steps) r = run.step(scene({3, 11}), 0.1);
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->seq, 1u);
  EXPECT_NEAR(r.event->travel_distance, 0.1 * (10 + steps), 1e-9);
}

TEST(Detector, RefractoryDistanceAbsorbsMaximaRightAfterAnEvent) {
  auto cfg = config();
  cfg.refractory_distance = 0.5;
  Runner run(cfg);
  run.step(scene({11}));
  bd::StepResult r;
  for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({11, 20}), 0.05);
  ASSERT_TRUE(r.event);
  // A maximum born 0.1 m later is absorbed.
  for (int k = 0; k < 8; ++k) EXPECT_FALSE(run.step(scene({4, 11, 20}), 0.05).event);
}

TEST(Detector, SeededRandomPolicyIsReproducible) {
  auto decisions = [](uint64_t seed) {
    auto cfg = config();
    cfg.seed = seed;
    Runner run(cfg);
    std::vector<int> xs;
    run.step(scene({11}));
    for (int b = 0; b < 40; ++b) {
      // Alternate which side the new maximum appears on; each is confirmed, then vanishes.
      const int32_t side = (b % 2) ? 3 : 20;
      for (int k = 0; k < 4; ++k) {
        const auto r = run.step(scene({11, side}));
        if (r.event) xs.push_back(r.event->decision);
      }
      for (int k = 0; k < 2; ++k) run.step(scene({11}));
      // Return the focus straight ahead if the branch was taken.
      run.det.set_plan({});
    }
    return xs;
  };
  const auto a = decisions(7), b = decisions(7), c = decisions(8);
  ASSERT_GE(a.size(), 10u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const int ones = static_cast<int>(std::count(a.begin(), a.end(), 1));
  EXPECT_GT(ones, 0);
  EXPECT_LT(ones, static_cast<int>(a.size()));
}

TEST(Detector, RejectsBadConfigNamingTheField) {
  auto cfg = config();
  cfg.wheel_base = 0.0;
  try {
    bd::Detector d(cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_base"), std::string::npos);
  }
}
