#include "engine/trajectory_blend.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tests/engine/trajectory_expect.hpp"

namespace psplab {
namespace {

using namespace trajectory_expect;

// --- RampIn ---------------------------------------------------------------------------------

TEST(RampIn, StartsAtRestAtTheInnerStart) {
  const RampIn ramp(std::make_unique<Circle>(), 2.0);
  expect_same_sample(ramp.sample(0.0), {Vec3(0.03, 0.0, 0.40), Vec3::Zero(), Vec3::Zero()}, kTol);
  // The speed grows monotonically to the circle's speed over the ramp.
  double previous_speed = 0.0;
  for (double t : times_between(0.0, 2.0, 50)) {
    const double speed = ramp.sample(t).velocity.norm();
    EXPECT_GT(speed, previous_speed);
    previous_speed = speed;
  }
  EXPECT_NEAR(ramp.sample(2.0).velocity.norm(), 2 * kPi * 0.03 / 4.0, kTol);
}

TEST(RampIn, MatchesTheInnerTrajectoryDelayedByHalfTheRampAfterIt) {
  const Circle circle;
  const RampIn ramp(circle.clone(), 2.0);
  for (double t : times_between(2.0, 20.0, 100)) expect_same_sample(ramp.sample(t), circle.sample(t - 1.0), 1e-12);
  const Waypoints path(three_point_path());
  const RampIn ramped_path(path.clone(), 0.6);
  for (double t : times_between(0.6, 8.0, 100)) expect_same_sample(ramped_path.sample(t), path.sample(t - 0.3), 1e-12);
}

TEST(RampIn, DerivativesMatchFiniteDifferencesThroughTheRampEnd) {
  const double ramp_time = 1.7;
  std::vector<double> times = times_between(0.0, 6.0, 300);
  for (double offset : {-3e-7, -5e-8, 0.0, 5e-8, 3e-7}) times.push_back(ramp_time + offset);
  for (double near_start : {2e-7, 1e-6, 1e-4}) times.push_back(near_start);
  expect_derivatives_match(RampIn(std::make_unique<Circle>(), ramp_time), times);
  expect_derivatives_match(RampIn(std::make_unique<FigureEight>(), ramp_time), times);
  expect_derivatives_match(RampIn(std::make_unique<Waypoints>(three_point_path()), ramp_time), times);
}

TEST(RampIn, ReportsTheInnerKindAndClonesDeeply) {
  auto ramp = std::make_unique<RampIn>(std::make_unique<Helix>(), 1.0);
  EXPECT_EQ(ramp->kind(), "helix");
  EXPECT_DOUBLE_EQ(ramp->ramp_time(), 1.0);
  const std::unique_ptr<Trajectory> copy = ramp->clone();
  const ToolSample expected = ramp->sample(3.3);
  ramp.reset();
  expect_same_sample(copy->sample(3.3), expected, 0.0);
}

// --- Transition -----------------------------------------------------------------------------

TEST(Transition, StartsOnTheOldPathAndEndsOnTheNewOneWithContinuousDerivatives) {
  auto from = std::make_shared<const Circle>();
  FigureEightParams eight;
  eight.centre = Vec3(0.01, 0.02, 0.39);
  auto to = std::make_shared<const FigureEight>(eight);
  const double from_time = 2.7, duration = 0.5;
  const Transition join(from, from_time, to, duration);
  expect_same_sample(join.sample(0.0), from->sample(from_time), 1e-15);
  for (double t : times_between(duration, 10.0, 100)) expect_same_sample(join.sample(t), to->sample(t), 0.0);
  // Just inside each end the blend agrees to first order in h: no step in p, v or a.
  const double h = 1e-6;
  const ToolSample start = join.sample(h), old_path = from->sample(from_time + h);
  expect_vec_near(start.position, old_path.position, 1e-12);
  expect_vec_near(start.velocity, old_path.velocity, 1e-9);
  expect_vec_near(start.acceleration, old_path.acceleration, 1e-4);  // ẅ·Δp ≈ 60·(h/T)/T²·Δp
  const ToolSample end = join.sample(duration - h), new_path = to->sample(duration - h);
  expect_vec_near(end.position, new_path.position, 1e-12);
  expect_vec_near(end.velocity, new_path.velocity, 1e-9);
  expect_vec_near(end.acceleration, new_path.acceleration, 1e-4);
  std::vector<double> times = times_between(0.0, 1.0, 300);
  for (double t : {1e-6, 0.25, duration - 1e-6}) times.push_back(t);
  expect_derivatives_match(join, times);
  EXPECT_EQ(join.kind(), "figure_eight");
  EXPECT_DOUBLE_EQ(join.coverage_time(), duration + to->coverage_time());
}

TEST(Transition, NamesWhatItJoinsAndWhen) {
  auto from = std::make_shared<const Circle>();
  auto to = std::make_shared<const Point>();
  const Transition join(from, 2.5, to, 0.75);
  EXPECT_EQ(join.from(), from);
  EXPECT_EQ(join.from_time(), 2.5);
  EXPECT_EQ(join.to(), to);
  EXPECT_EQ(join.duration(), 0.75);
}

TEST(Transition, NestsAtMostKMaxDepthDeep) {
  std::shared_ptr<const Trajectory> current = std::make_shared<const Circle>();
  for (int depth = 1; depth <= Transition::kMaxDepth; ++depth) {
    auto next = std::make_shared<const Transition>(current, 0.1, std::make_shared<const Point>(), 0.5);
    EXPECT_EQ(next->depth(), depth);
    current = next;
  }
  expect_error([&] { Transition(current, 0.1, std::make_shared<const Point>(), 0.5); }, "transition.depth");
  expect_error([] { Transition(nullptr, 0.0, std::make_shared<const Point>(), 0.5); }, "transition.from");
  expect_error([] { Transition(std::make_shared<const Point>(), 0.0, std::make_shared<const Point>(), 0.0); },
               "transition.duration");
}

TEST(RampIn, CoverageIsTheInnerCoveragePlusHalfTheRampButAtLeastTheRamp) {
  EXPECT_DOUBLE_EQ(RampIn(std::make_unique<Circle>(), 2.0).coverage_time(), 5.0);
  EXPECT_DOUBLE_EQ(RampIn(std::make_unique<Point>(), 2.0).coverage_time(), 2.0);
  expect_coverage_is_tight(RampIn(std::make_unique<Circle>(), 2.0));
}

TEST(RampIn, BadParametersNameTheField) {
  expect_error([] { RampIn(std::make_unique<Circle>(), 0.0); }, "ramp_in.ramp_time");
  expect_error([] { RampIn(std::make_unique<Circle>(), std::nan("")); }, "ramp_in.ramp_time");
  expect_error([] { RampIn(nullptr, 1.0); }, "ramp_in.inner");
}

}  // namespace
}  // namespace psplab
