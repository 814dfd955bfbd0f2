// MujocoCheck: psplab's dynamics against MuJoCo's on the same robot, torques and start (≥ 0.3 s,
// gravity, payload, viscous friction): within 0.1 % of the travel, and converging as MuJoCo's loop
// closures stiffen. A model difference shows as a floor the error cannot go below (3 g of slider
// mass, left in MuJoCo by mistake, stops the position error at 2e-5 m, 0.06 % of the travel).
#include "server/crosscheck/mujoco_check.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

TEST(MujocoCheck, AgreesWithinATenthOfAPercentOfTheTravelAndConverges) {
  const CrossCheckConfig config;
  ASSERT_GE(config.duration, 0.3);
  const CrossCheckResult r = cross_check_mujoco(config, {{1e-3, 1e-4}, {2e-4, 1e-4}, {1e-4, 5e-5}});
  EXPECT_EQ(r.mujoco_version, "2.2.2");
  EXPECT_GT(r.travel, 0.02) << "the motion must be large enough to test the coupling";
  ASSERT_EQ(r.runs.size(), 3u);
  for (std::size_t i = 1; i < r.runs.size(); ++i) {
    EXPECT_LT(r.runs[i].position_error, 0.5 * r.runs[i - 1].position_error) << i;
    EXPECT_LT(r.runs[i].velocity_error, r.runs[i - 1].velocity_error) << i;
    EXPECT_LT(r.runs[i].constraint_gap, r.runs[i - 1].constraint_gap) << i;
  }
  EXPECT_LT(r.runs.back().position_error, 1e-3 * r.travel);
  EXPECT_LT(r.runs.back().velocity_error, 5e-3 * r.speed);
}

}  // namespace
}  // namespace psplab
