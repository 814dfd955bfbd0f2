// PID baseline: the law and its reported surface, its defaults as the linear part of the
// sliding-mode surface, and a point hold against gravity.
#include "engine/pid.hpp"

#include <gtest/gtest.h>

#include "engine/sliding_mode.hpp"
#include "tests/engine/controller_testing.hpp"

namespace psplab {
namespace {

TEST(PidLaw, ProportionalIntegralDerivative) {
  Pid pid;
  pid.set_param("kp", 0.3);
  pid.set_param("ki", 5.0);
  pid.set_param("kd", 0.01);
  const JointSignals in{.angle_ref = 0.2, .rate_ref = 1.0, .angle = 0.15, .rate = 1.2, .period = 2e-3};
  pid.update(in);
  const ControlOutput out = pid.update(in);  // integral = 2 · 0.05 · 2e-3
  const double integral = 2 * 0.05 * 2e-3;
  EXPECT_DOUBLE_EQ(out.u_smc, 0.3 * 0.05 + 5.0 * integral + 0.01 * -0.2);
  EXPECT_DOUBLE_EQ(out.s, -0.2 + (0.3 / 0.01) * 0.05 + (5.0 / 0.01) * integral);
  EXPECT_EQ(out.u_fnn, 0);
  EXPECT_EQ(out.torque, out.u_smc);
}

TEST(PidLaw, DefaultsAreTheLinearPartOfTheSlidingSurface) {
  // u = K·s with K = D1/φ: inside the boundary layer PID and SMC command the same torque.
  Pid pid;
  SlidingMode smc;
  const double gain = smc.param("D1") / smc.param("phi");
  EXPECT_DOUBLE_EQ(pid.param("kd"), gain);
  EXPECT_DOUBLE_EQ(pid.param("kp"), gain * smc.param("k1"));
  EXPECT_DOUBLE_EQ(pid.param("ki"), gain * smc.param("k2"));
  for (int i = 0; i < 200; ++i) {
    const JointSignals in = test_support::varied_signals(i);
    const ControlOutput a = pid.update(in);
    const ControlOutput b = smc.update(in);
    ASSERT_LT(std::abs(b.s), smc.param("phi"));
    EXPECT_NEAR(a.torque, b.torque, 1e-15);
    EXPECT_NEAR(a.s, b.s, 1e-12);
  }
}

TEST(PidTracking, HoldsAPointAgainstGravity) {
  Pid pid;
  const auto result = test_support::hold_point(pid, 0.1, 3.0);
  EXPECT_LT(result.late_max_error, 1e-6) << "rad over the last second";
  EXPECT_LT(result.max_error, 0.2);
}

}  // namespace
}  // namespace psplab
