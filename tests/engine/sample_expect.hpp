#pragma once
// Bit-for-bit comparison of simulation samples, shared by every test of determinism (a rerun, a copy,
// a checkpoint restored, a live session against a headless run).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "engine/simulation.hpp"

namespace psplab::sample_expect {

inline std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

inline void expect_bitwise(const Vec3& a, const Vec3& b, const char* what, std::int64_t step) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(a[i]), bits(b[i])) << what << "[" << i << "] at step " << step;
}

/// Every Sample field except compute_time (wall-clock), bit for bit.
inline void expect_same_sample(const Sample& a, const Sample& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(bits(a.time), bits(b.time)) << "time at step " << a.step;
  expect_bitwise(a.tool_desired, b.tool_desired, "tool_desired", a.step);
  expect_bitwise(a.tool_actual, b.tool_actual, "tool_actual", a.step);
  EXPECT_EQ(bits(a.tool_error), bits(b.tool_error)) << "tool_error at step " << a.step;
  expect_bitwise(a.angle_desired, b.angle_desired, "angle_desired", a.step);
  expect_bitwise(a.angle_actual, b.angle_actual, "angle_actual", a.step);
  expect_bitwise(a.angle_error, b.angle_error, "angle_error", a.step);
  expect_bitwise(a.rate_error, b.rate_error, "rate_error", a.step);
  expect_bitwise(a.torque, b.torque, "torque", a.step);
  expect_bitwise(a.u_fnn, b.u_fnn, "u_fnn", a.step);
  expect_bitwise(a.u_smc, b.u_smc, "u_smc", a.step);
  expect_bitwise(a.surface, b.surface, "surface", a.step);
  EXPECT_EQ(a.rules, b.rules) << "rules at step " << a.step;
  EXPECT_EQ(a.saturated, b.saturated) << "saturated at step " << a.step;
  EXPECT_EQ(a.at_stop, b.at_stop) << "at_stop at step " << a.step;
  EXPECT_EQ(a.disturbances, b.disturbances) << "disturbances at step " << a.step;
  EXPECT_EQ(bits(a.loop_time), bits(b.loop_time)) << "loop_time at step " << a.step;
}

}  // namespace psplab::sample_expect
