// SMC alone: surface, boundary layer and sign, and its shortfall (docs/model.md §5, Baselines):
// with D1 = 0.01 N·m below the 0.017 N·m gravity load it cannot hold the motor, while D1 above the load can.
#include "engine/sliding_mode.hpp"

#include <gtest/gtest.h>

#include "tests/engine/controller_testing.hpp"

namespace psplab {
namespace {

using test_support::hold_point;

TEST(SmcLaw, SurfaceAndBoundaryLayer) {
  SlidingMode smc;
  const ControlOutput first = smc.update({.angle_ref = 0.01, .rate_ref = 0.1, .period = 1e-3});
  EXPECT_DOUBLE_EQ(first.s, 0.1 + 40 * 0.01 + 400 * 0.01 * 1e-3);
  EXPECT_DOUBLE_EQ(first.u_smc, 0.01 * first.s / 2.0);
  EXPECT_EQ(first.u_fnn, 0);
  EXPECT_EQ(first.torque, first.u_smc);
  smc.reset();
  EXPECT_EQ(smc.update({.rate_ref = 3.0, .period = 1e-3}).u_smc, 0.01) << "saturated at D1 for s > φ";
  EXPECT_EQ(smc.update({.rate_ref = -30.0, .period = 1e-3}).u_smc, -0.01);
}

TEST(SmcLaw, SignWithoutBoundaryLayer) {
  SlidingMode smc;
  smc.set_param("boundary_layer", 0);
  EXPECT_EQ(smc.update({.rate_ref = 1e-6, .period = 1e-3}).u_smc, 0.01);
  EXPECT_EQ(smc.update({.rate_ref = -1e-6, .period = 1e-3}).u_smc, -0.01);
  smc.reset();
  EXPECT_EQ(smc.update({.period = 1e-3}).u_smc, 0) << "sgn(0) = 0";
}

TEST(SmcTracking, SagsWhenD1IsBelowTheGravityLoad) {
  SlidingMode smc;
  ASSERT_LT(smc.param("D1"), test_support::JointPlant::kGravityTorque);
  const auto result = hold_point(smc, 0.1, 3.0);
  EXPECT_LT(result.final_angle, 0.1 - 100.0) << "rad: the motor falls, |u| <= D1 < τ_g";
}

TEST(SmcTracking, HoldsWhenD1IsAboveTheGravityLoad) {
  SlidingMode smc;
  smc.set_param("D1", 0.02);
  const auto result = hold_point(smc, 0.1, 3.0);
  EXPECT_LT(result.late_max_error, 1e-6);
}

}  // namespace
}  // namespace psplab
