#pragma once
// Checks shared by the trajectory tests (trajectory_test.cpp, trajectory_blend_test.cpp): derivatives
// against central differences, samples against samples, coverage times against the visited path,
// and errors naming their field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "engine/trajectory.hpp"

namespace psplab::trajectory_expect {

inline constexpr double kTol = 1e-12;  // [m], [m/s], [m/s²]: exact formulas

/// Evenly spread times in [t0, t1], offset so that they avoid round numbers.
inline std::vector<double> times_between(double t0, double t1, int count) {
  std::vector<double> times;
  for (int i = 0; i < count; ++i) times.push_back(t0 + (t1 - t0) * (i + 0.318) / count);
  return times;
}

/// Velocity and acceleration agree with central differences of position and velocity.
inline void expect_derivatives_match(const Trajectory& trajectory, const std::vector<double>& times) {
  const double h = 1e-7;    // [s]
  const double tol = 1e-6;  // absolute [m/s], [m/s²], plus the same relative
  for (double t : times) {
    const ToolSample s = trajectory.sample(t);
    const ToolSample before = trajectory.sample(t - h);
    const ToolSample after = trajectory.sample(t + h);
    const Vec3 velocity_fd = (after.position - before.position) / (2 * h);
    const Vec3 acceleration_fd = (after.velocity - before.velocity) / (2 * h);
    EXPECT_LE((s.velocity - velocity_fd).norm(), tol * (1 + s.velocity.norm()))
        << trajectory.kind() << " t = " << t << ": v = " << s.velocity.transpose() << ", finite difference "
        << velocity_fd.transpose();
    EXPECT_LE((s.acceleration - acceleration_fd).norm(), tol * (1 + s.acceleration.norm()))
        << trajectory.kind() << " t = " << t << ": a = " << s.acceleration.transpose() << ", finite difference "
        << acceleration_fd.transpose();
  }
}

inline void expect_vec_near(const Vec3& actual, const Vec3& expected, double tol) {
  EXPECT_LE((actual - expected).norm(), tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

inline void expect_same_sample(const ToolSample& actual, const ToolSample& expected, double tol) {
  expect_vec_near(actual.position, expected.position, tol);
  expect_vec_near(actual.velocity, expected.velocity, tol);
  expect_vec_near(actual.acceleration, expected.acceleration, tol);
}

/// Largest distance from a position visited in [0, horizon] to the positions visited in
/// [0, covered], and the spacing of the covered samples (the resolution of that distance).
struct CoverageGap {
  double gap;
  double spacing;
};

inline CoverageGap coverage_gap(const Trajectory& trajectory, double covered, double horizon) {
  const int covered_samples = 5000;
  std::vector<Vec3> covered_set;
  for (int i = 0; i <= covered_samples; ++i)
    covered_set.push_back(trajectory.sample(covered * i / covered_samples).position);
  double spacing = 0.0;
  for (std::size_t i = 1; i < covered_set.size(); ++i)
    spacing = std::max(spacing, (covered_set[i] - covered_set[i - 1]).norm());
  double gap = 0.0;
  for (double t : times_between(0.0, horizon, 2000)) {
    const Vec3 p = trajectory.sample(t).position;
    double nearest_squared = std::numeric_limits<double>::infinity();
    for (const Vec3& q : covered_set) nearest_squared = std::min(nearest_squared, (p - q).squaredNorm());
    gap = std::max(gap, std::sqrt(nearest_squared));
  }
  return {gap, spacing};
}

/// coverage_time() covers every position up to several times longer, and a quarter less does not.
inline void expect_coverage_is_tight(const Trajectory& trajectory) {
  const double coverage = trajectory.coverage_time();
  const double horizon = 4 * coverage + 7.3;
  const CoverageGap full = coverage_gap(trajectory, coverage, horizon);
  EXPECT_LE(full.gap, full.spacing + 1e-12) << trajectory.kind() << " coverage " << coverage;
  const CoverageGap short_span = coverage_gap(trajectory, 0.75 * coverage, horizon);
  EXPECT_GT(short_span.gap, 10 * full.spacing) << trajectory.kind() << " coverage " << coverage;
}

/// Runs `make` and expects a TrajectoryError naming `field`.
inline void expect_error(const std::function<void()>& make, const std::string& field) {
  try {
    make();
    ADD_FAILURE() << "no error, expected one for " << field;
  } catch (const TrajectoryError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(field + ": ", 0), 0u) << e.what();
  }
}

/// Three corners with durations and dwells: a small open path.
inline WaypointsParams three_point_path() {
  WaypointsParams params;
  params.start = Vec3(0.0, 0.0, 0.40);
  params.points = {
      {Vec3(0.04, 0.0, 0.40), 1.5, 0.5}, {Vec3(0.04, 0.02, 0.36), 0.8, 0.0}, {Vec3(-0.01, 0.0, 0.42), 2.0, 1.0}};
  return params;
}

}  // namespace psplab::trajectory_expect
