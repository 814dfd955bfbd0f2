#include "engine/trajectory.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "tests/engine/trajectory_expect.hpp"

namespace psplab {
namespace {

using namespace trajectory_expect;

/// A circle whose acceleration has the wrong sign: the derivative check must catch it.
class CircleWithWrongAcceleration final : public Trajectory {
 public:
  std::string_view kind() const override { return "broken"; }
  ToolSample sample(double t) const override {
    ToolSample s = circle_.sample(t);
    s.acceleration = -s.acceleration;
    return s;
  }
  double coverage_time() const override { return circle_.coverage_time(); }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<CircleWithWrongAcceleration>(*this); }

 private:
  Circle circle_;
};

/// A circle claiming half its period as coverage: the coverage check must catch it.
class CircleWithShortCoverage final : public Trajectory {
 public:
  std::string_view kind() const override { return "broken"; }
  ToolSample sample(double t) const override { return circle_.sample(t); }
  double coverage_time() const override { return 0.5 * circle_.coverage_time(); }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<CircleWithShortCoverage>(*this); }

 private:
  Circle circle_;
};

TEST(TrajectoryChecks, DetectBrokenTrajectories) {
  EXPECT_NONFATAL_FAILURE(expect_derivatives_match(CircleWithWrongAcceleration{}, times_between(0.0, 4.0, 1)),
                          "finite difference");
  EXPECT_NONFATAL_FAILURE(expect_coverage_is_tight(CircleWithShortCoverage{}), "coverage");
}

// --- Circle ---------------------------------------------------------------------------------

TEST(Circle, StartsOnPlusXMovingCounterClockwise) {
  const Circle circle;
  const double omega = 2 * kPi / 4.0;
  const ToolSample s = circle.sample(0.0);
  expect_vec_near(s.position, Vec3(0.03, 0.0, 0.40), kTol);
  expect_vec_near(s.velocity, Vec3(0.0, 2 * kPi * 0.03 / 4.0, 0.0), kTol);
  expect_vec_near(s.acceleration, Vec3(-0.03 * omega * omega, 0.0, 0.0), kTol);
  expect_vec_near(circle.sample(1.0).position, Vec3(0.0, 0.03, 0.40), kTol);  // quarter turn
}

TEST(Circle, ConstantRadiusHeightAndSpeedWithTheGivenPeriod) {
  const Circle circle;
  const Vec3 centre(0.0, 0.0, 0.40);
  for (double t : times_between(0.0, 20.0, 200)) {
    const ToolSample s = circle.sample(t);
    EXPECT_NEAR((s.position - centre).norm(), 0.03, kTol);
    EXPECT_NEAR(s.position.z(), 0.40, kTol);
    EXPECT_NEAR(s.velocity.norm(), 2 * kPi * 0.03 / 4.0, kTol);
    expect_same_sample(circle.sample(t + 4.0), s, 1e-12);
  }
}

TEST(Circle, ClockwiseAndPhase) {
  CircleParams params;
  params.clockwise = true;
  expect_vec_near(Circle(params).sample(1.0).position, Vec3(0.0, -0.03, 0.40), kTol);
  params = {};
  params.phase = kPi / 2;
  params.centre = Vec3(0.01, -0.02, 0.35);
  params.radius = 0.05;
  const ToolSample s = Circle(params).sample(0.0);
  expect_vec_near(s.position, Vec3(0.01, 0.03, 0.35), kTol);
  expect_vec_near(s.velocity, Vec3(-2 * kPi * 0.05 / 4.0, 0.0, 0.0), kTol);
}

TEST(Circle, DerivativesMatchFiniteDifferences) {
  expect_derivatives_match(Circle{}, times_between(0.0, 13.0, 300));
  CircleParams clockwise;
  clockwise.clockwise = true;
  clockwise.period = 0.7;
  expect_derivatives_match(Circle(clockwise), times_between(0.0, 3.0, 100));
}

// --- Helix ----------------------------------------------------------------------------------

/// Times in [0, t_end] at least 1 ms away from the helix turning points (multiples of rise_time).
std::vector<double> helix_times(double rise_time, double t_end) {
  std::vector<double> times;
  for (double t : times_between(0.0, t_end, 400)) {
    const double to_turn = std::abs(t - rise_time * std::round(t / rise_time));
    if (to_turn > 1e-3) times.push_back(t);
  }
  return times;
}

TEST(Helix, RisesLinearlyByTheRiseOverTheTurnsAboveTheCircle) {
  const Helix helix;  // rise 0.04 m from 0.38 m over 3 turns of 4 s, turns round over 1 s
  const Circle circle;
  expect_vec_near(helix.sample(0.0).position, Vec3(0.03, 0.0, 0.38), kTol);
  for (double t : times_between(0.0, 11.5, 100)) {  // up to the start of the rounded top
    const ToolSample s = helix.sample(t);
    const ToolSample c = circle.sample(t);
    EXPECT_NEAR(s.position.z(), 0.38 + 0.04 * t / 12.0, kTol);
    EXPECT_NEAR(s.velocity.z(), 0.04 / 12.0, kTol);
    EXPECT_NEAR(s.acceleration.z(), 0.0, kTol);
    EXPECT_NEAR((s.position - c.position).head<2>().norm(), 0.0, kTol);
    EXPECT_NEAR((s.velocity - c.velocity).head<2>().norm(), 0.0, kTol);
  }
  for (int turn = 1; turn <= 2; ++turn)
    expect_vec_near(helix.sample(4.0 * turn).position, Vec3(0.03, 0.0, 0.38 + 0.04 * turn / 3), 1e-12);
}

TEST(Helix, RepeatGoesBackDownAtTheSameRate) {
  const Helix helix;
  for (double t : times_between(12.5, 23.5, 100)) {
    const ToolSample s = helix.sample(t);
    EXPECT_NEAR(s.position.z(), 0.42 - 0.04 * (t - 12.0) / 12.0, kTol);
    EXPECT_NEAR(s.velocity.z(), -0.04 / 12.0, kTol);
  }
  for (double t : times_between(0.5, 24.5, 300))  // z cycle of 24 s, after the start at rest height
    expect_same_sample(helix.sample(t + 24.0), helix.sample(t), 1e-12);
}

TEST(Helix, TurnsRoundSmoothlyAtTopAndBottom) {
  const Helix helix;
  const double rate = 0.04 / 12.0;  // [m/s]
  const double turn = 1.0;          // [s]
  for (double corner : {12.0, 24.0, 36.0}) {
    const bool top = std::fmod(corner, 24.0) != 0.0;
    // The apex: vertical speed zero, height short of the sharp corner by 0.15625·rate·turn_time.
    const ToolSample apex = helix.sample(corner);
    EXPECT_NEAR(apex.velocity.z(), 0.0, kTol);
    EXPECT_NEAR(apex.position.z(), top ? 0.42 - 0.15625 * rate * turn : 0.38 + 0.15625 * rate * turn, 1e-12);
    // The window's edges join the linear profile with equal position, speed and zero acceleration.
    for (double edge : {corner - 0.5 * turn, corner + 0.5 * turn}) {
      const ToolSample in = helix.sample(edge - (edge < corner ? -1e-9 : 1e-9));
      const ToolSample out = helix.sample(edge + (edge < corner ? -1e-9 : 1e-9));
      expect_same_sample(in, out, 1e-9);
      EXPECT_NEAR(in.acceleration.z(), 0.0, 1e-9);
    }
    // Peak vertical acceleration of the minimum-jerk speed change 2·rate: 1.875·2·rate/turn_time.
    double peak = 0;
    for (double t : times_between(corner - 0.5, corner + 0.5, 1000))
      peak = std::max(peak, std::abs(helix.sample(t).acceleration.z()));
    EXPECT_NEAR(peak, 1.875 * 2 * rate / turn, 1e-3 * peak);
  }
  std::vector<double> times = times_between(0.0, 50.0, 2000);
  for (double t : {11.5, 12.0, 12.5, 23.5, 24.0, 24.5}) times.push_back(t);
  expect_derivatives_match(helix, times);
}

TEST(Helix, ZeroTurnTimeKeepsTheSharpCorner) {
  HelixParams params;
  params.turn_time = 0.0;
  const Helix helix(params);
  for (double turn : {12.0, 24.0, 36.0}) {
    expect_vec_near(helix.sample(turn - 1e-9).position, helix.sample(turn + 1e-9).position, 1e-9);
    EXPECT_NEAR(helix.sample(turn - 1e-3).velocity.z(), -helix.sample(turn + 1e-3).velocity.z(), kTol);
  }
  EXPECT_NEAR(helix.sample(12.0).position.z(), 0.42, kTol);
  EXPECT_DOUBLE_EQ(helix.coverage_time(), 24.0);
}

TEST(Helix, HoldKeepsCirclingAtTheTop) {
  HelixParams params;
  params.after = HelixEnd::kHold;
  params.turns = 2.3;  // any number of turns may hold
  const Helix helix(params);
  const double rise_time = 2.3 * 4.0;
  const Circle circle;
  for (double t : times_between(rise_time + 0.5, 60.0, 100)) {  // after the rounded stop
    const ToolSample s = helix.sample(t);
    EXPECT_NEAR(s.position.z(), 0.42, kTol);
    EXPECT_EQ(s.velocity.z(), 0.0);
    EXPECT_EQ(s.acceleration.z(), 0.0);
    EXPECT_NEAR((s.position - circle.sample(t).position).head<2>().norm(), 0.0, kTol);
  }
  std::vector<double> times = times_between(rise_time - 1.0, rise_time + 1.0, 200);
  times.push_back(rise_time - 0.5);
  times.push_back(rise_time + 0.5);
  expect_derivatives_match(helix, times);
}

TEST(Helix, TurnTimeIsCappedAtTheRiseTime) {
  HelixParams params;
  params.turns = 0.5;
  params.period = 1.0;     // rise time 0.5 s
  params.turn_time = 5.0;  // capped to 0.5 s
  const Helix helix(params);
  EXPECT_DOUBLE_EQ(helix.coverage_time(), 1.0 + 0.25);
  expect_derivatives_match(helix, times_between(0.0, 5.0, 500));
}

TEST(Helix, DerivativesMatchFiniteDifferences) {
  HelixParams sharp;
  sharp.turn_time = 0.0;
  expect_derivatives_match(Helix(sharp), helix_times(12.0, 50.0));
  HelixParams params;
  params.after = HelixEnd::kHold;
  params.clockwise = true;
  params.rise = -0.03;
  expect_derivatives_match(Helix(params), times_between(0.0, 30.0, 400));
}

// --- Point ----------------------------------------------------------------------------------

TEST(Point, HoldsItsPositionAtRest) {
  PointParams params;
  params.position = Vec3(0.01, -0.02, 0.37);
  const Point point(params);
  for (double t : times_between(0.0, 100.0, 50)) {
    const ToolSample s = point.sample(t);
    EXPECT_EQ(s.position, params.position);
    EXPECT_EQ(s.velocity, Vec3::Zero());
    EXPECT_EQ(s.acceleration, Vec3::Zero());
  }
  EXPECT_EQ(Point{}.sample(0.0).position, Vec3(0.0, 0.0, 0.40));
  expect_derivatives_match(point, times_between(0.0, 5.0, 10));
}

// --- Waypoints ------------------------------------------------------------------------------
TEST(Waypoints, PassesThroughEveryPointAtRestAtTheCumulativeTimes) {
  const WaypointsParams params = three_point_path();
  const Waypoints path(params);
  const std::vector<double> arrivals{1.5, 1.5 + 0.5 + 0.8, 1.5 + 0.5 + 0.8 + 2.0};
  expect_same_sample(path.sample(0.0), {params.start, Vec3::Zero(), Vec3::Zero()}, kTol);
  for (std::size_t k = 0; k < arrivals.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(path.arrival_time(k), arrivals[k], kTol);
    const ToolSample at_rest{params.points[k].position, Vec3::Zero(), Vec3::Zero()};
    expect_same_sample(path.sample(arrivals[k]), at_rest, kTol);
    // Still there at the end of the dwell.
    expect_same_sample(path.sample(arrivals[k] + params.points[k].dwell), at_rest, kTol);
  }
  // Moving before each dwell ends, between points.
  EXPECT_GT(path.sample(0.75).velocity.norm(), 0.01);
  EXPECT_GT(path.sample(2.2).velocity.norm(), 0.01);
  for (double t : {4.8, 5.9, 100.0, 1e6})
    expect_same_sample(path.sample(t), {params.points[2].position, Vec3::Zero(), Vec3::Zero()}, kTol);
}

TEST(Waypoints, StraightSegmentsWithMinimumJerkTiming) {
  const WaypointsParams params = three_point_path();
  const Waypoints path(params);
  const Vec3 from = params.points[0].position, to = params.points[1].position;
  const double start = 2.0, duration = 0.8;
  for (double tau : {0.1, 0.25, 0.5, 0.9}) {
    const double s = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
    expect_vec_near(path.sample(start + tau * duration).position, from + s * (to - from), kTol);
  }
  // Peak speed 15/8 of the mean speed, at mid-segment, along the segment.
  const Vec3 mid_velocity = path.sample(start + 0.5 * duration).velocity;
  expect_vec_near(mid_velocity, 1.875 * (to - from) / duration, kTol);
}

TEST(Waypoints, DefaultIsAClosedSquare) {
  const Waypoints path;
  EXPECT_EQ(path.params().points.size(), 4u);
  EXPECT_NEAR(path.coverage_time(), 4.0, kTol);
  expect_vec_near(path.sample(1.0).position, Vec3(0.03, 0.0, 0.40), kTol);
  expect_vec_near(path.sample(2.0).position, Vec3(0.03, 0.03, 0.40), kTol);
  expect_vec_near(path.sample(4.0).position, path.sample(0.0).position, kTol);
}

TEST(Waypoints, DerivativesMatchFiniteDifferencesAcrossSegmentBoundaries) {
  const Waypoints path(three_point_path());
  std::vector<double> times = times_between(0.0, 7.0, 300);
  for (std::size_t k = 0; k < 3; ++k) {
    for (double offset : {-3e-7, -5e-8, 0.0, 5e-8, 3e-7}) {
      times.push_back(path.arrival_time(k) + offset);
      times.push_back(path.arrival_time(k) + path.params().points[k].dwell + offset);
    }
  }
  expect_derivatives_match(path, times);
  expect_derivatives_match(Waypoints{}, times_between(0.0, 5.0, 200));
}

// --- FigureEight ----------------------------------------------------------------------------

TEST(FigureEight, LissajousShapeAtFixedHeight) {
  const FigureEight eight;  // a = 0.03, b = 0.015, period 6 s
  const double omega = 2 * kPi / 6.0;
  expect_vec_near(eight.sample(0.0).position, Vec3(0.0, 0.0, 0.40), kTol);
  expect_vec_near(eight.sample(0.0).velocity, Vec3(0.03 * omega, 2 * 0.015 * omega, 0.0), kTol);
  expect_vec_near(eight.sample(0.75).position, Vec3(0.03 * std::sqrt(0.5), 0.015, 0.40), kTol);
  expect_vec_near(eight.sample(1.5).position, Vec3(0.03, 0.0, 0.40), kTol);
  expect_vec_near(eight.sample(3.0).position, Vec3(0.0, 0.0, 0.40), kTol);  // crossing
  expect_vec_near(eight.sample(3.75).position, Vec3(-0.03 * std::sqrt(0.5), 0.015, 0.40), kTol);
  for (double t : times_between(0.0, 30.0, 200)) {
    const ToolSample s = eight.sample(t);
    EXPECT_NEAR(s.position.z(), 0.40, kTol);
    EXPECT_NEAR(s.position.x(), 0.03 * std::sin(omega * t), kTol);
    EXPECT_NEAR(s.position.y(), 0.015 * std::sin(2 * omega * t), kTol);
  }
}

TEST(FigureEight, DerivativesMatchFiniteDifferences) {
  expect_derivatives_match(FigureEight{}, times_between(0.0, 20.0, 300));
  FigureEightParams params;
  params.centre = Vec3(0.02, 0.01, 0.33);
  params.period = 1.3;
  params.y_amplitude = 0.04;
  expect_derivatives_match(FigureEight(params), times_between(0.0, 4.0, 100));
}

// --- All kinds ------------------------------------------------------------------------------

TEST(TrajectoryKinds, FactoryMakesEveryKindWithDefaults) {
  const std::vector<std::string_view> expected{"circle", "helix", "point", "waypoints", "figure_eight"};
  const auto kinds = trajectory_kinds();
  ASSERT_EQ(std::vector<std::string_view>(kinds.begin(), kinds.end()), expected);
  for (std::string_view kind : kinds) {
    const std::unique_ptr<Trajectory> trajectory = make_trajectory(kind);
    EXPECT_EQ(trajectory->kind(), kind);
    const std::unique_ptr<Trajectory> copy = trajectory->clone();
    EXPECT_EQ(copy->kind(), kind);
    expect_same_sample(copy->sample(1.23), trajectory->sample(1.23), 0.0);
  }
  expect_error([] { make_trajectory("square"); }, "kind");
}

TEST(TrajectoryCoverage, ValuesPerKind) {
  EXPECT_DOUBLE_EQ(Circle{}.coverage_time(), 4.0);
  EXPECT_DOUBLE_EQ(Helix{}.coverage_time(), 24.5);
  HelixParams hold;
  hold.after = HelixEnd::kHold;
  EXPECT_DOUBLE_EQ(Helix(hold).coverage_time(), 16.5);
  EXPECT_DOUBLE_EQ(Point{}.coverage_time(), 0.0);
  EXPECT_DOUBLE_EQ(Waypoints(three_point_path()).coverage_time(), 4.8);
  EXPECT_DOUBLE_EQ(FigureEight{}.coverage_time(), 6.0);
}

TEST(TrajectoryCoverage, CoversEveryLaterPositionAndIsTight) {
  expect_coverage_is_tight(Circle{});
  expect_coverage_is_tight(Helix{});
  HelixParams params;
  params.turns = 2.5;
  params.period = 1.0;
  expect_coverage_is_tight(Helix(params));
  params.after = HelixEnd::kHold;
  params.turns = 1.7;
  expect_coverage_is_tight(Helix(params));
  expect_coverage_is_tight(Waypoints(three_point_path()));
  expect_coverage_is_tight(FigureEight{});
  const Point point;
  const CoverageGap gap = coverage_gap(point, point.coverage_time(), 10.0);
  EXPECT_EQ(gap.gap, 0.0);
}

// --- Validation -----------------------------------------------------------------------------

TEST(TrajectoryErrors, MessageNamesFieldRangeAndValue) {
  CircleParams params;
  params.radius = -1.0;
  try {
    Circle circle(params);
    FAIL() << "negative radius accepted";
  } catch (const TrajectoryError& e) {
    EXPECT_EQ(e.field(), "circle.radius");
    EXPECT_STREQ(e.what(), "circle.radius: must be in (0, 0.2] m, got -1");
  }
  params = {};
  params.period = 0.0;
  try {
    Circle circle(params);
    FAIL() << "zero period accepted";
  } catch (const TrajectoryError& e) {
    EXPECT_STREQ(e.what(), "circle.period: must be in [0.1, 3600] s, got 0");
  }
}

TEST(TrajectoryErrors, BadParametersNameTheField) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  expect_error(
      [&] {
        CircleParams p;
        p.centre.y() = nan;
        Circle{p};
      },
      "circle.centre");
  expect_error(
      [&] {
        CircleParams p;
        p.radius = nan;
        Circle{p};
      },
      "circle.radius");
  expect_error(
      [&] {
        CircleParams p;
        p.radius = 0.0;
        Circle{p};
      },
      "circle.radius");
  expect_error(
      [&] {
        CircleParams p;
        p.radius = 0.25;
        Circle{p};
      },
      "circle.radius");
  expect_error(
      [&] {
        CircleParams p;
        p.period = inf;
        Circle{p};
      },
      "circle.period");
  expect_error(
      [&] {
        CircleParams p;
        p.phase = 7.0;
        Circle{p};
      },
      "circle.phase");

  expect_error(
      [&] {
        HelixParams p;
        p.centre_xy.x() = inf;
        Helix{p};
      },
      "helix.centre_xy");
  expect_error(
      [&] {
        HelixParams p;
        p.radius = -0.01;
        Helix{p};
      },
      "helix.radius");
  expect_error(
      [&] {
        HelixParams p;
        p.period = 0.0;
        Helix{p};
      },
      "helix.period");
  expect_error(
      [&] {
        HelixParams p;
        p.z_start = nan;
        Helix{p};
      },
      "helix.z_start");
  expect_error(
      [&] {
        HelixParams p;
        p.rise = 0.5;
        Helix{p};
      },
      "helix.rise");
  expect_error(
      [&] {
        HelixParams p;
        p.turns = 0.0;
        Helix{p};
      },
      "helix.turns");
  expect_error(
      [&] {
        HelixParams p;
        p.turns = 2.3;
        Helix{p};
      },
      "helix.turns");  // repeat needs k/2
  expect_error(
      [&] {
        HelixParams p;
        p.turn_time = -1.0;
        Helix{p};
      },
      "helix.turn_time");

  expect_error(
      [&] {
        PointParams p;
        p.position.z() = nan;
        Point{p};
      },
      "point.position");

  expect_error(
      [&] {
        WaypointsParams p;
        p.start.x() = inf;
        Waypoints{p};
      },
      "waypoints.start");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points.clear();
        Waypoints{p};
      },
      "waypoints.points");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points.assign(1001, p.points.front());
        Waypoints{p};
      },
      "waypoints.points");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[1].duration = 0.0;
        Waypoints{p};
      },
      "waypoints.points[1].duration");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[0].duration = -1.0;
        Waypoints{p};
      },
      "waypoints.points[0].duration");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[0].duration = 1e-300;  // shorter than a period: the acceleration would overflow
        Waypoints{p};
      },
      "waypoints.points[0].duration");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[0].position.z() = 1e308;  // finite, but its segment's acceleration is not
        Waypoints{p};
      },
      "waypoints.points[0].position");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[3].duration = nan;
        Waypoints{p};
      },
      "waypoints.points[3].duration");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[2].dwell = -0.1;
        Waypoints{p};
      },
      "waypoints.points[2].dwell");
  expect_error(
      [&] {
        WaypointsParams p;
        p.points[2].position.y() = nan;
        Waypoints{p};
      },
      "waypoints.points[2].position");

  expect_error(
      [&] {
        FigureEightParams p;
        p.centre.z() = nan;
        FigureEight{p};
      },
      "figure_eight.centre");
  expect_error(
      [&] {
        FigureEightParams p;
        p.x_amplitude = 0.0;
        FigureEight{p};
      },
      "figure_eight.x_amplitude");
  expect_error(
      [&] {
        FigureEightParams p;
        p.y_amplitude = nan;
        FigureEight{p};
      },
      "figure_eight.y_amplitude");
  expect_error(
      [&] {
        FigureEightParams p;
        p.period = 0.0;
        FigureEight{p};
      },
      "figure_eight.period");
}

TEST(TrajectoryErrors, AcceptsTheEdgesOfTheRanges) {
  CircleParams circle;
  circle.radius = 0.2;
  circle.period = 0.1;
  circle.phase = -2 * kPi;
  EXPECT_NO_THROW(Circle{circle});
  HelixParams helix;
  helix.turns = 0.5;
  helix.rise = -0.4;
  EXPECT_NO_THROW(Helix{helix});
  WaypointsParams path;
  const Waypoint corner = path.points.front();
  path.points.assign(1000, corner);
  EXPECT_NO_THROW(Waypoints{path});
}

}  // namespace
}  // namespace psplab
