#include "engine/simulation_changes.hpp"

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "engine/trajectory_blend.hpp"
#include "tests/engine/simulation_testing.hpp"

namespace psplab {
namespace {

using simulation_testing::circle;
using simulation_testing::default_model;

TEST(Simulation, ScheduledChangesTakeEffectAtTheirStepAndAreLogged) {
  Simulation sim(default_model(), {}, circle());
  sim.schedule(0.0105, SetPayload{1.2});
  std::vector<ChangeRecord> log;
  for (int k = 0; k < 20; ++k) {
    sim.step();
    log.insert(log.end(), sim.last_changes().begin(), sim.last_changes().end());
  }
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].step, 11);  // first step with t ≥ 10.5 ms is t = 11 ms
  EXPECT_EQ(log[0].what, "payload 1.2 kg");
  EXPECT_DOUBLE_EQ(sim.conditions().payload_mass, 1.2);
  EXPECT_TRUE(sim.last_sample().disturbances & kFlagPayload);
}

TEST(Simulation, InvalidChangesAreRefusedAndNothingChanges) {
  Simulation sim(default_model(), {}, circle());
  EXPECT_THROW(sim.apply(SetPayload{-1.0}), SimulationError);
  EXPECT_THROW(sim.apply(SetFault{Vec3(1, 2, 1)}), SimulationError);
  EXPECT_THROW(sim.apply(SetControllerParam{"k1", std::nan(""), -1}), ParamError);
  EXPECT_THROW(sim.apply(SetController{"lqr"}), ParamError);
  PointParams far;
  far.position = Vec3(0, 0, 0.9);
  EXPECT_THROW(sim.apply(SetTrajectory{std::make_shared<const Point>(far)}), SimulationError);
  EXPECT_THROW(sim.check(SetPayload{-1.0}), SimulationError);
  EXPECT_DOUBLE_EQ(sim.conditions().payload_mass, 0.5);
}

/// Tool-reference position, speed and acceleration from the recorded samples by finite differences:
/// the largest speed jump [m/s] and acceleration jump [m/s²] between neighbouring control periods.
struct ReferenceJumps {
  double speed = 0;
  double acceleration = 0;
};

ReferenceJumps reference_jumps(const std::vector<Vec3>& p, double dt) {
  ReferenceJumps jumps;
  for (std::size_t k = 3; k < p.size(); ++k) {
    const Vec3 v1 = (p[k - 1] - p[k - 2]) / dt, v2 = (p[k] - p[k - 1]) / dt;
    const Vec3 a1 = (p[k - 1] - 2 * p[k - 2] + p[k - 3]) / (dt * dt), a2 = (p[k] - 2 * p[k - 1] + p[k - 2]) / (dt * dt);
    jumps.speed = std::max(jumps.speed, (v2 - v1).norm());
    jumps.acceleration = std::max(jumps.acceleration, (a2 - a1).norm());
  }
  return jumps;
}

/// The reference tool positions of a circle run that switches trajectory at 1.3 s (and again at
/// 1.5 s, inside the first blend), with the given transition time. The reference does not depend on
/// the controller; PID follows even the stepped one without a fault (DGFNC is lost by a 20 mm step at
/// any setting, docs/dgfnc-interaction.md).
std::vector<Vec3> switched_reference(double transition) {
  Simulation sim(default_model(), {}, std::make_shared<const RampIn>(std::make_unique<Circle>(), kDefaultRampIn),
                 "pid");
  FigureEightParams eight;
  eight.centre = Vec3(0.005, 0.01, 0.39);
  HelixParams helix;
  helix.z_start = 0.395;
  sim.schedule(1.3, SetTrajectory{std::make_shared<const FigureEight>(eight), transition});
  sim.schedule(1.5, SetTrajectory{std::make_shared<const Helix>(helix), transition});
  std::vector<Vec3> p;
  std::size_t changes = 0;
  for (int k = 0; k < 3000; ++k) {
    EXPECT_TRUE(sim.step());
    p.push_back(sim.last_sample().tool_desired);
    changes += sim.last_changes().size();
  }
  EXPECT_EQ(changes, 2u);
  return p;
}

TEST(Simulation, ChangingTrajectoryBlendsWithoutAStepInPositionSpeedOrAcceleration) {
  // In 1 ms a smooth reference changes speed by a·dt ≤ 1 mm/s (a ≲ 1 m/s² for a 0.5 s blend of
  // millimetres) and acceleration by jerk·dt ≤ 0.05 m/s² (jerk ≲ 50 m/s³); a step shows as one jump.
  const ReferenceJumps smooth = reference_jumps(switched_reference(kDefaultRampIn), 1e-3);
  EXPECT_LE(smooth.speed, 1e-3);
  EXPECT_LE(smooth.acceleration, 0.05);
  const ReferenceJumps stepped = reference_jumps(switched_reference(0.0), 1e-3);
  EXPECT_GT(stepped.speed, 10 * smooth.speed);  // the check sees a step when there is one
}

TEST(Simulation, DistantTrajectoryIsJoinedAtBoundedSpeedAndResetStartsOnIt) {
  Simulation sim(default_model(), {}, circle());
  PointParams away;
  away.position = Vec3(-0.02, 0.03, 0.37);
  sim.apply(SetTrajectory{std::make_shared<const Point>(away), 0.5});
  const auto* join = dynamic_cast<const Transition*>(&sim.trajectory());
  ASSERT_NE(join, nullptr);
  const double distance = (away.position - Vec3(0.03, 0, 0.40)).norm();
  EXPECT_DOUBLE_EQ(join->duration(), 1.875 * distance / kMaxJoinSpeed);
  double peak_speed = 0;
  for (int k = 0; k <= 2000; ++k) peak_speed = std::max(peak_speed, sim.trajectory().sample(k * 1e-3).velocity.norm());
  // The displacement term peaks at kMaxJoinSpeed; the old path's own speed (2π·30 mm / 4 s) fades out.
  EXPECT_LE(peak_speed, kMaxJoinSpeed + 2 * kPi * 0.03 / 4.0);
  EXPECT_GE(peak_speed, 0.9 * kMaxJoinSpeed);
  sim.reset();
  EXPECT_LE((sim.pose().tool - away.position).norm(), 1e-12);
  EXPECT_EQ(&sim.trajectory(), &sim.requested_trajectory());
}
TEST(Simulation, ControllerParamChangeAppliesToOneJoint) {
  Simulation sim(default_model(), {}, circle());
  sim.apply(SetControllerParam{"k1", 30.0, 1});
  EXPECT_EQ(sim.controller(0).param("k1"), 40.0);
  EXPECT_EQ(sim.controller(1).param("k1"), 30.0);
}

TEST(Simulation, HoldsAtMostTheDocumentedNumberOfDisturbances) {
  Simulation sim(default_model(), {}, circle(), "pid");
  Disturbance later;
  later.start = 100.0;
  for (std::size_t k = 0; k < kMaxHeldDisturbances; ++k) sim.apply(AddDisturbance{later});
  EXPECT_THROW(sim.apply(AddDisturbance{later}), SimulationLimitError);
  EXPECT_EQ(sim.disturbances().size(), kMaxHeldDisturbances);
  sim.apply(RemoveDisturbance{3});
  EXPECT_NO_THROW(sim.apply(AddDisturbance{later}));  // room again
  EXPECT_EQ(sim.next_disturbance_id(), kMaxHeldDisturbances + 2);
}

TEST(Simulation, DescribeNamesTheChangeAsApplied) {
  Simulation sim(default_model(), {}, circle(), "pid");
  const SetControllerParam kp{"kp", 30.0, 1};
  sim.apply(kp);
  EXPECT_EQ(sim.describe(kp), "param kp = 30 on joint 1");
  const SetTrajectory helix{std::make_shared<const Helix>(HelixParams{}), 0.5};
  sim.apply(helix);
  EXPECT_NE(sim.describe(helix).find("trajectory helix, joined over"), std::string::npos);
}

TEST(Simulation, AChangeIsRefusedBetweenTheHalvesOfAStep) {
  Simulation sim(default_model(), {}, circle());
  ASSERT_TRUE(sim.step_control());
  EXPECT_THROW(sim.apply(SetPayload{1.0}), std::logic_error) << "it would reach into the period under way";
  ASSERT_TRUE(sim.step_plant(0.0));
  EXPECT_NO_THROW(sim.apply(SetPayload{1.0}));
  EXPECT_DOUBLE_EQ(sim.conditions().payload_mass, 1.0);
}

}  // namespace
}  // namespace psplab
