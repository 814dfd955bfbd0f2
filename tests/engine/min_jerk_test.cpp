#include "engine/min_jerk.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

TEST(MinJerk, RestToRestFromZeroToOne) {
  const MinJerkSample start = min_jerk(0.0);
  const MinJerkSample end = min_jerk(1.0);
  EXPECT_EQ(start.value, 0.0);
  EXPECT_EQ(start.first_derivative, 0.0);
  EXPECT_EQ(start.second_derivative, 0.0);
  EXPECT_DOUBLE_EQ(end.value, 1.0);
  EXPECT_NEAR(end.first_derivative, 0.0, 1e-12);
  EXPECT_NEAR(end.second_derivative, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(end.integral, 0.5);
}

TEST(MinJerk, KnownInteriorValues) {
  const MinJerkSample mid = min_jerk(0.5);
  EXPECT_DOUBLE_EQ(mid.value, 0.5);
  EXPECT_DOUBLE_EQ(mid.first_derivative, 1.875);  // peak rate 15/8
  EXPECT_NEAR(mid.second_derivative, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(mid.integral, 2.5 / 16 - 3.0 / 32 + 1.0 / 64);
  EXPECT_DOUBLE_EQ(min_jerk(0.25).value, 10.0 / 64 - 15.0 / 256 + 6.0 / 1024);
}

TEST(MinJerk, DerivativesAndIntegralMatchNumerics) {
  const double h = 1e-6;
  double integral = 0.0;  // midpoint rule, step dx
  const int steps = 20000;
  const double dx = 1.0 / steps;
  for (int i = 0; i < steps; ++i) {
    integral += min_jerk((i + 0.5) * dx).value * dx;
    const double x = (i + 1) * dx;
    if (i % 97 != 0 || x > 1.0 - h) continue;
    const MinJerkSample s = min_jerk(x);
    SCOPED_TRACE(x);
    EXPECT_NEAR(s.first_derivative, (min_jerk(x + h).value - min_jerk(x - h).value) / (2 * h), 1e-7);
    EXPECT_NEAR(s.second_derivative, (min_jerk(x + h).first_derivative - min_jerk(x - h).first_derivative) / (2 * h),
                1e-7);
    EXPECT_NEAR(s.integral, integral, 1e-9);
  }
  EXPECT_NEAR(integral, 0.5, 1e-9);
}

TEST(MinJerk, ClampedToRestOutsideTheUnitInterval) {
  const MinJerkSample before = min_jerk(-0.3);
  EXPECT_EQ(before.value, 0.0);
  EXPECT_EQ(before.first_derivative, 0.0);
  EXPECT_EQ(before.second_derivative, 0.0);
  EXPECT_EQ(before.integral, 0.0);
  const MinJerkSample after = min_jerk(2.5);
  EXPECT_EQ(after.value, 1.0);
  EXPECT_EQ(after.first_derivative, 0.0);
  EXPECT_EQ(after.second_derivative, 0.0);
  EXPECT_DOUBLE_EQ(after.integral, 2.0);
}

}  // namespace
}  // namespace psplab
