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
  c.opening_gap = 0.0;  // the synthetic scenes have no walls to judge openings by
  return c;
}

// A scene whose profile is its ranges (a room of radius 3 m by default), for the opening test:
// the maxima are given, the focus a smooth rise at beam 11 (3.4 m).
Scene shaped(std::vector<std::pair<int, float>> ranges, std::vector<int32_t> maxima) {
  Scene s;
  s.ranges.assign(kBeams, 3.0f);
  s.ranges[10] = 3.2f;
  s.ranges[11] = 3.4f;
  s.ranges[12] = 3.2f;
  for (auto [i, r] : ranges) s.ranges[static_cast<size_t>(i)] = r;
  s.profile = s.ranges;
  s.maxima = std::move(maxima);
  return s;
}
bd::DetectorConfig opening_config() {
  bd::DetectorConfig c = config();
  c.opening_gap = 0.3;
  c.opening_memory = 1.0;
  return c;
}
// The body whose base tracks set-points between scans and whose branch places are interpolated.
bd::DetectorConfig tracking_config() {
  bd::DetectorConfig c = config();
  c.base_tracking = true;
  c.interpolate_events = true;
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
// Steps through `s` n times; the number of branch events.
int branches(Runner& run, const Scene& s, int n) {
  int events = 0;
  for (int k = 0; k < n; ++k) events += run.step(s).event ? 1 : 0;
  return events;
}
}  // namespace

TEST(Detector, FollowsTheSingleMaximumWithoutEvents) {
  Runner run(config());
  const Scene s = scene({11});
  for (int k = 0; k < 20; ++k) {
    const auto r = run.step(s);
    EXPECT_FALSE(r.event.has_value());
    // Full speed, slightly reduced by the heading (speed * cos(theta_f)).
    EXPECT_NEAR(r.command.linear, 0.3 * std::cos(beam_angle(11)), 1e-12);
    // eq. (1): yaw rate = k_p * theta_f / wheel_base, held until the next scan.
    EXPECT_NEAR(r.command.angular, 0.3 * beam_angle(11) / 0.3, 1e-9);
    EXPECT_DOUBLE_EQ(r.command.yaw_gain, 0.0);
    EXPECT_TRUE(std::isinf(r.command.stop_after));
  }
}

TEST(Detector, WithBaseTrackingEquationOneIsASetPoint) {
  Runner run(tracking_config());
  const Scene s = scene({11});
  for (int k = 0; k < 5; ++k) {
    const auto r = run.step(s);
    // eq. (1) as a set-point: heading theta_f, yaw rate = k_p * (theta_f - turned) / wheel_base.
    EXPECT_NEAR(r.command.heading, beam_angle(11), 1e-9);
    EXPECT_NEAR(r.command.yaw_gain, 0.3 / 0.3, 1e-12);
    EXPECT_NEAR(situated::initial_twist(r.command).angular, 0.3 * beam_angle(11) / 0.3, 1e-9);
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

// A bump in a continuous wall (the far corner of a room or bend) against a maximum seen past an
// occlusion edge (a side opening): beams 17-19, with a col at beam 21 so its basin stays inside
// the arc.
TEST(Detector, AMaximumWithoutAnOcclusionEdgeIsNoOpening) {
  const std::vector<std::pair<int, float>> col = {{20, 3.0f}, {21, 2.8f}, {22, 3.0f}, {23, 3.0f}};
  auto with = [&](std::vector<std::pair<int, float>> r) {
    r.insert(r.end(), col.begin(), col.end());
    return shaped(r, {11, 18});
  };
  const Scene corner = with({{17, 3.2f}, {18, 3.4f}, {19, 3.2f}});
  const Scene opening = with({{18, 4.5f}, {19, 4.5f}});
  {
    Runner run(opening_config());
    run.step(shaped({}, {11}));
    EXPECT_EQ(branches(run, corner, 10), 0);  // given up after its Delta T
  }
  {
    Runner run(config());  // the paper: every new maximum
    run.step(shaped({}, {11}));
    EXPECT_EQ(branches(run, corner, 10), 1);
  }
  for (double gap : {0.15, 0.3, 1.0}) {
    auto cfg = opening_config();
    cfg.opening_gap = gap;
    Runner run(cfg);
    run.step(shaped({}, {11}));
    EXPECT_EQ(branches(run, opening, 10), 1) << "gap " << gap;
  }
}

// A maximum born at the arc's end with no edge of its own counts when an occluding corner seen
// within opening_memory of travel now lies beyond it (the edge went out of the arc first).
TEST(Detector, AnOcclusionEdgeLeftBehindStillMakesAnOpeningAtTheArcsEnd) {
  // The corner: beam 20 ends 1.2 m away (59 deg left), beams past it reach 3 m.
  const Scene edge = shaped({{20, 1.2f}, {21, 1.2f}, {22, 1.2f}, {23, 1.2f}}, {11});
  const Scene plain = shaped({}, {11});
  // The new maximum rises smoothly to the left end of the arc.
  const Scene rising = shaped({{21, 3.1f}, {22, 3.2f}, {23, 3.3f}}, {11, 23});
  for (double memory : {1.0, 0.5}) {
    auto cfg = opening_config();
    cfg.opening_memory = memory;
    Runner run(cfg);
    run.step(edge, 0.0);
    for (int k = 0; k < 20; ++k) run.step(plain);  // 0.9 m on: the corner is 105 deg to the left
    EXPECT_EQ(branches(run, rising, 10), memory > 0.9 ? 1 : 0) << "memory " << memory;
  }
}

// A robot held at an event keeps scanning: the corners it sees again are not remembered again,
// and the memory ends opening_memory behind the robot.
TEST(Detector, RemembersEachCornerOncePerPlaceAndForgetsThemBehind) {
  const Scene edge = shaped({{20, 1.2f}, {21, 1.2f}, {22, 1.2f}, {23, 1.2f}}, {11});
  Runner run(opening_config());
  run.step(edge);
  run.step(edge);
  const size_t seen = run.det.remembered_corners();
  EXPECT_GT(seen, 0u);
  for (int k = 0; k < 1000; ++k) run.step(edge, 0.0);
  EXPECT_EQ(run.det.remembered_corners(), seen);
  for (int k = 0; k < 40; ++k) run.step(shaped({}, {11}));  // 1.8 m on, past no corner
  EXPECT_EQ(run.det.remembered_corners(), 0u);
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
  EXPECT_GT(situated::initial_twist(r.command).angular, 0.0);  // turning left toward it
  // Next branch: x = 0 keeps the focus on beam 20 although a new maximum appears at 3.
  r = {};
  for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({3, 20}));
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->decision, 0);
  EXPECT_NEAR(run.det.focus_angle(), beam_angle(20), 1e-9);
  EXPECT_EQ(run.det.plan_remaining(), 0u);
}

TEST(Detector, AtAForkADecisionNamesTheSameOpeningWhicheverTheFocusWasOn) {
  // Two openings about equally far off the heading, at beams 8 (right) and 15 (left); the focus
  // on either of them when the other is born. x = 1 takes the left one and x = 0 the right one
  // both times.
  auto cfg = config();
  cfg.side_tie = 0.5;
  for (uint8_t x : {uint8_t{0}, uint8_t{1}}) {
    for (int focus : {8, 15}) {
      Runner run(cfg);
      std::vector<uint8_t> plan{x};
      run.det.set_plan(plan);
      run.step(scene({focus}));
      bd::StepResult r;
      for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({8, 15}));
      ASSERT_TRUE(r.event);
      EXPECT_EQ(r.event->decision, x);
      EXPECT_NEAR(run.det.focus_angle(), beam_angle(x == 1 ? 15 : 8), 1e-9) << "focus at " << focus << ", x " << int(x);
    }
  }
  // A side branch (the focus ahead, the new one far off the heading) keeps the paper's meaning:
  // x = 0 keeps the focus, on the right of the new one here as in the mirrored case.
  for (int side : {2, 21}) {
    Runner run(cfg);
    std::vector<uint8_t> plan{0};
    run.det.set_plan(plan);
    run.step(scene({11}));
    bd::StepResult r;
    for (int k = 0; k < 5 && !r.event; ++k) r = run.step(scene({11, side}));
    ASSERT_TRUE(r.event);
    EXPECT_NEAR(run.det.focus_angle(), beam_angle(11), 1e-9) << "new maximum at " << side;
  }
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
  Runner run(tracking_config());
  run.step(scene({11}));
  const auto r = run.step(scene({11}, 0.4f));  // forward range below 0.5 m
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->kind, bd::EventKind::Terminal);
  EXPECT_EQ(r.event->source, bd::DecisionSource::None);
  EXPECT_TRUE(run.det.turning());
  EXPECT_DOUBLE_EQ(r.command.linear, 0.0);
  EXPECT_GT(r.command.angular, 0.0);
  EXPECT_DOUBLE_EQ(r.command.yaw_limit, std::numbers::pi);  // the base ends the turn at pi
  // Rotate in place at the commanded rate until pi is covered; each set-point asks for the rest.
  int steps = 0;
  double turned = 0.0;
  while (run.det.turning() && steps < 100) {
    const auto q = run.step(scene({11}), 0.0, 1.2 * kPeriod);
    turned += 1.2 * kPeriod;
    if (run.det.turning()) {
      EXPECT_FALSE(q.event);
      EXPECT_DOUBLE_EQ(q.command.linear, 0.0);
      EXPECT_NEAR(q.command.yaw_limit, std::numbers::pi - turned, 1e-9);
    }
    ++steps;
  }
  EXPECT_FALSE(run.det.turning());
  EXPECT_NEAR(steps * 1.2 * kPeriod, std::numbers::pi, 1.2 * kPeriod + 0.05);
}

TEST(Detector, TravelDistanceIsTheOdometricPathSinceTheLastEvent) {
  // At the scans: the event is at the scan that confirms it.
  Runner held(config());
  held.step(scene({11}));
  bd::StepResult h;
  int n = 0;
  for (; n < 5 && !h.event; ++n) h = held.step(scene({11, 20}), 0.05);
  ASSERT_TRUE(h.event);
  EXPECT_NEAR(h.event->travel_distance, 0.05 * n, 1e-9);
  // Interpolated between scans.
  Runner run(tracking_config());
  run.step(scene({11}));
  bd::StepResult r;
  int steps = 0;
  for (; steps < 5 && !r.event; ++steps) r = run.step(scene({11, 20}), 0.05);
  ASSERT_TRUE(r.event);
  // The maximum was born midway between the scan without it and the first with it (0.025 m);
  // the branch is where Delta T (0.45 s at 0.3 m/s: 0.135 m) ended after that, between scans.
  const double first = 0.025 + 0.135;
  EXPECT_EQ(steps, 4);
  EXPECT_NEAR(r.event->travel_distance, first, 1e-9);
  // Second event: only the path after the first one's place counts.
  for (int k = 0; k < 10; ++k) run.step(scene({11}), 0.1);
  r = {};
  steps = 0;
  for (; steps < 5 && !r.event; ++steps) r = run.step(scene({3, 11}), 0.1);
  ASSERT_TRUE(r.event);
  EXPECT_EQ(r.event->seq, 1u);
  const double second = 0.2 + 1.0 + 0.05 + 0.135;  // born midway through the first 0.1 m scan
  EXPECT_NEAR(r.event->travel_distance, second - first, 1e-9);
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

TEST(Detector, WithInterpolationTheBranchPlaceDoesNotDependOnWhereTheScansFall) {
  // The same continuous approach seen with scans falling at two phases: the maximum appears at
  // 1.0 m of path; scans every 0.045 m starting at 0 or at 0.02 m. The branch's place differs
  // by less than a scan's travel, and the next event's p^l is measured from it.
  auto place = [](double phase) {
    Runner run(tracking_config());
    run.step(scene({11}), 0.0);
    double path = 0.0;
    run.step(scene({11}), phase);
    path += phase;
    for (int k = 0; k < 200; ++k) {
      path += 0.045;
      const auto r = run.step(path >= 1.0 ? scene({11, 20}) : scene({11}), 0.045);
      if (r.event) return r.event->travel_distance;
    }
    return -1.0;
  };
  const double a = place(0.0), b = place(0.02);
  ASSERT_GT(a, 0.0);
  ASSERT_GT(b, 0.0);
  EXPECT_NEAR(a, 1.0 + 0.135, 0.0225 + 1e-9);
  EXPECT_NEAR(b, 1.0 + 0.135, 0.0225 + 1e-9);
}

TEST(Detector, WithBaseTrackingTheApproachToADeadEndStopsJustInsideTheTerminalRange) {
  Runner run(tracking_config());
  run.step(scene({11}));
  const auto r = run.step(scene({11}, 0.62f));
  EXPECT_FALSE(r.event);
  EXPECT_NEAR(r.command.stop_after, 0.62 - 0.5 + 0.02, 1e-6);
  EXPECT_GT(r.command.linear, 0.0);
  EXPECT_TRUE(std::isinf(run.step(scene({11}, std::numeric_limits<float>::infinity())).command.stop_after));
}

TEST(Detector, WallsOnBothSidesCentreTheRobot) {
  // Left wall 0.4 m away, right 0.6 m (beams beyond 60 degrees): the heading leans right.
  Scene s = scene({11});
  for (int i = 0; i < kBeams; ++i) {
    const double a = beam_angle(i);
    if (std::abs(a) >= std::numbers::pi / 3.0)
      s.ranges[static_cast<size_t>(i)] = static_cast<float>((a > 0 ? 0.4 : 0.6) / std::abs(std::sin(a)));
  }
  auto cfg = tracking_config();
  cfg.centring_range = 1.0;
  Runner run(cfg);
  run.step(s);
  const auto r = run.step(s);
  EXPECT_NEAR(r.command.heading, beam_angle(11) + cfg.k_centre * (0.4 - 0.6) / 1.0, 1e-3);
  cfg.centring_range = 0.0;
  Runner off(cfg);
  off.step(s);
  EXPECT_NEAR(off.step(s).command.heading, beam_angle(11), 1e-9);
}

TEST(Detector, AContactBacksOffTurnsAwayAndResumes) {
  auto cfg = tracking_config();
  Runner run(cfg);
  run.step(scene({11}));
  Scene touch = scene({11});
  touch.ranges[20] = 0.2f;  // something at the left, within contact_distance
  auto r = run.step(touch);
  EXPECT_FALSE(r.event);
  EXPECT_LT(r.command.linear, 0.0);
  EXPECT_NEAR(r.command.stop_after, cfg.backoff_distance, 1e-12);
  EXPECT_EQ(run.det.recoveries(), 1u);
  // Backing: 0.1 m done, 0.05 m left.
  r = run.step(touch, 0.1);
  EXPECT_LT(r.command.linear, 0.0);
  EXPECT_NEAR(r.command.stop_after, cfg.backoff_distance - 0.1, 1e-9);
  // Backed off: turn right (away from the left), in place.
  r = run.step(scene({11}), 0.05);
  EXPECT_DOUBLE_EQ(r.command.linear, 0.0);
  EXPECT_LT(r.command.angular, 0.0);
  EXPECT_NEAR(r.command.yaw_limit, cfg.recovery_turn, 1e-9);
  r = run.step(scene({11}), 0.0, -cfg.recovery_turn);
  // Resumed eq. (1), no event made by the recovery.
  EXPECT_FALSE(r.event);
  EXPECT_GT(r.command.linear, 0.0);
  EXPECT_GT(r.command.yaw_gain, 0.0);
  EXPECT_EQ(run.det.events(), 0u);
}

TEST(Detector, ABaseThatDoesNotMoveAsCommandedCountsAsStalled) {
  auto cfg = config();
  cfg.stall_scans = 3;
  bd::Detector det(cfg);
  const Scene s = scene({11});
  bd::Odometry o;
  o.linear = 0.3;
  det.step(s.view(0.0), o);
  // Moving as commanded: no recovery.
  for (int k = 1; k <= 5; ++k) EXPECT_GT(det.step(s.view(k * kPeriod), o).command.linear, 0.0);
  // The wheels turn (odometry advances) but the base reports no speed: after 3 scans, back off.
  o.linear = 0.0;
  bd::StepResult r;
  for (int k = 6; k <= 8; ++k) {
    o.x += 0.045;
    r = det.step(s.view(k * kPeriod), o);
  }
  EXPECT_LT(r.command.linear, 0.0);
  EXPECT_EQ(det.recoveries(), 1u);
}

TEST(Detector, FromTheWallTheTurnLeavesAlongTheDeadEndsAxis) {
  // An end wall 0.45 m ahead, skewed: its normal is 0.2 rad to the left of the heading.
  const double skew = 0.2;
  Scene s = scene({11});
  for (int i = 0; i < kBeams; ++i) {
    const double a = beam_angle(i);
    if (std::abs(a) <= 0.6) s.ranges[static_cast<size_t>(i)] = static_cast<float>(0.45 / std::cos(a - skew));
  }
  for (bool from_wall : {false, true}) {
    auto cfg = tracking_config();
    cfg.turn_from_wall = from_wall;
    Runner run(cfg);
    run.step(scene({11}));
    const auto r = run.step(s);
    ASSERT_TRUE(r.event);
    EXPECT_NEAR(r.command.yaw_limit, std::numbers::pi + (from_wall ? skew : 0.0), 1e-3);
  }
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
  cfg = config();
  cfg.opening_gap = -0.1;
  EXPECT_THROW(bd::Detector{cfg}, std::invalid_argument);
  cfg = config();
  cfg.opening_memory = std::nan("");
  EXPECT_THROW(bd::Detector{cfg}, std::invalid_argument);
}
