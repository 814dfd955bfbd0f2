#pragma once
// Shared by the controller test files: a one-motor plant J·θ̈ = τ − τ_g with the reflected inertia
// and gravity load of one 3-PSP motor at home (docs/model.md §3: M ≈ 12.8 kg in actuator metres, 0.017 N·m),
// a closed-loop point hold on it, a varied open-loop input sequence and a bitwise output comparison.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "engine/controller.hpp"

namespace psplab::test_support {

struct JointPlant {
  static constexpr double kInertia = 3.24e-5;      ///< J [kg·m²].
  static constexpr double kGravityTorque = 0.017;  ///< τ_g [N·m], pulls Θ down.

  double angle = 0;  ///< Θ [rad].
  double rate = 0;   ///< Θ̇ [rad/s].

  /// Advances by dt with torque held (exact for constant acceleration).
  void step(double torque, double dt) {
    const double accel = (torque - kGravityTorque) / kInertia;
    angle += rate * dt + 0.5 * accel * dt * dt;
    rate += accel * dt;
  }

  /// What a controller holding `angle_ref` at rest sees now.
  JointSignals signals(double angle_ref, double period) const {
    return {.angle_ref = angle_ref, .angle = angle, .rate = rate, .period = period};
  }
};

/// Result of holding a point in closed loop.
struct HoldResult {
  double final_error = 0;     ///< |e| [rad] at the end.
  double late_max_error = 0;  ///< max |e| [rad] over the last second.
  double max_error = 0;       ///< max |e| [rad] over the whole run.
  double final_angle = 0;     ///< Θ [rad] at the end.
};

/// Starts the plant at rest at Θ = 0 and holds Θ_ref = angle_ref with `controller` for
/// `seconds` at a 1 ms control period.
inline HoldResult hold_point(JointController& controller, double angle_ref, double seconds) {
  constexpr double kPeriod = 1e-3;
  const auto steps = static_cast<int>(std::lround(seconds / kPeriod));
  JointPlant plant;
  HoldResult result;
  for (int step = 0; step < steps; ++step) {
    const ControlOutput out = controller.update(plant.signals(angle_ref, kPeriod));
    plant.step(out.torque, kPeriod);
    const double error = std::abs(angle_ref - plant.angle);
    result.max_error = std::max(result.max_error, error);
    if (step >= steps - 1000) result.late_max_error = std::max(result.late_max_error, error);
    result.final_error = error;
    result.final_angle = plant.angle;
  }
  return result;
}

/// A deterministic, non-repeating input sequence (step i) with errors of a few mrad and rad/s.
inline JointSignals varied_signals(int i) {
  const double t = 1e-3 * i;
  return {.angle_ref = 0.02 * std::sin(3.1 * t),
          .rate_ref = 0.062 * std::cos(3.1 * t),
          .angle = 0.02 * std::sin(3.1 * t) + 0.004 * std::sin(17.0 * t + 0.3),
          .rate = 0.062 * std::cos(3.1 * t) + 0.5 * std::cos(23.0 * t),
          .period = 1e-3};
}

/// Every field of `a` and `b` is bit-identical.
inline void expect_bit_identical(const ControlOutput& a, const ControlOutput& b) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  EXPECT_EQ(bits(a.torque), bits(b.torque));
  EXPECT_EQ(bits(a.u_fnn), bits(b.u_fnn));
  EXPECT_EQ(bits(a.u_smc), bits(b.u_smc));
  EXPECT_EQ(bits(a.s), bits(b.s));
  EXPECT_EQ(bits(a.error), bits(b.error));
  EXPECT_EQ(bits(a.error_rate), bits(b.error_rate));
  EXPECT_EQ(a.saturated, b.saturated);
}

}  // namespace psplab::test_support
