#pragma once
// Shared fixtures of the live-session tests: a small scenario, a paused session, bitwise sample
// comparison.
#include <gtest/gtest.h>

#include <bit>
#include <nlohmann/json.hpp>

#include "server/live/command_json.hpp"
#include "server/live/live_session.hpp"

namespace psplab::live::testing {

/// Circle + DGFNC with modelled loop timing (bit-reproducible).
inline nlohmann::json circle_scenario() {
  return nlohmann::json::parse(R"({"trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                                   "simulation": {"loop_timing": "modelled"}})");
}

/// A paused, as-fast-as-possible session of `scenario` with small rings (not started).
inline LiveConfig paused_config(nlohmann::json scenario = circle_scenario()) {
  LiveConfig c;
  c.scenario = std::move(scenario);
  c.loop_timing = LoopTiming::modelled;
  c.speed = kUnlimitedSpeed;
  c.start_paused = true;
  c.sample_capacity = 1u << 12;
  c.realtime_priority = false;
  return c;
}

/// Parses a command for `session` from {"op": …} JSON text.
inline Command command(const LiveSession& session, const char* text) {
  return parse_command(nlohmann::json::parse(text), session.action_context());
}

/// call() that must succeed.
inline Reply ok(LiveSession& session, Command c) {
  Reply r = session.call(std::move(c));
  EXPECT_TRUE(r.ok) << r.error.field << ": " << r.error.message;
  return r;
}

inline std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

inline void expect_bitwise(const Vec3& a, const Vec3& b, const char* what, std::int64_t step) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(a[i]), bits(b[i])) << what << "[" << i << "] at step " << step;
}

/// Every Sample field except compute_time, bit for bit.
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

}  // namespace psplab::live::testing
