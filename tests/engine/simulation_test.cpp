#include "engine/simulation.hpp"

#include <gtest/gtest.h>

namespace psplab {
namespace {

std::shared_ptr<const RobotModel> default_model() { return std::make_shared<const RobotModel>(); }
std::shared_ptr<const Trajectory> circle() { return std::make_shared<const Circle>(); }

/// Every recorded field but the wall-clock compute time.
void expect_same_sample(const Sample& a, const Sample& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.tool_actual, b.tool_actual);
  EXPECT_EQ(a.tool_desired, b.tool_desired);
  EXPECT_EQ(a.angle_actual, b.angle_actual);
  EXPECT_EQ(a.torque, b.torque);
  EXPECT_EQ(a.u_fnn, b.u_fnn);
  EXPECT_EQ(a.surface, b.surface);
  EXPECT_EQ(a.rules, b.rules);
  EXPECT_EQ(a.disturbances, b.disturbances);
  EXPECT_EQ(a.loop_time, b.loop_time);
}

/// A run with noise, a payload change and a push, so every channel of determinism is exercised.
std::vector<Sample> busy_run() {
  Simulation sim(default_model(), {}, circle(), "dgfnc");
  sim.apply(SetSensorNoise{{1e-4, 1e-3}});
  sim.schedule(0.3, SetPayload{1.0});
  Disturbance push;
  push.force = Vec3(10, 0, 0);
  push.start = 0.2;
  sim.schedule(0.2, AddDisturbance{push});
  std::vector<Sample> out;
  for (int k = 0; k < 600; ++k) {
    EXPECT_TRUE(sim.step());
    out.push_back(sim.last_sample());
  }
  return out;
}

TEST(Simulation, StartsAtRestAtTheTrajectoryStart) {
  Simulation sim(default_model(), {}, circle());
  EXPECT_LE((sim.pose().tool - Vec3(0.03, 0, 0.40)).norm(), 1e-12);
  EXPECT_EQ(sim.state().velocity, Vec3::Zero());
  ASSERT_TRUE(sim.step());
  EXPECT_NEAR(sim.last_sample().tool_error, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(sim.time(), 1e-3);
}

TEST(Simulation, TwoRunsAreBitIdentical) {
  const auto a = busy_run(), b = busy_run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) expect_same_sample(a[k], b[k]);
  EXPECT_NE(a[100].tool_actual, a[400].tool_actual);
}

TEST(Simulation, ScheduledChangesTakeEffectAtTheirStepAndAreLogged) {
  Simulation sim(default_model(), {}, circle());
  sim.schedule(0.0105, SetPayload{1.2});
  for (int k = 0; k < 20; ++k) sim.step();
  ASSERT_EQ(sim.change_log().size(), 1u);
  EXPECT_EQ(sim.change_log()[0].step, 11);  // first step with t ≥ 10.5 ms is t = 11 ms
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
  EXPECT_TRUE(sim.change_log().empty());
  EXPECT_DOUBLE_EQ(sim.conditions().payload_mass, 0.5);
}

TEST(Simulation, UnreachableTrajectoryIsRejectedNamingTheTime) {
  CircleParams big;
  big.radius = 0.15;
  try {
    Simulation sim(default_model(), {}, std::make_shared<const Circle>(big));
    FAIL() << "accepted an unreachable circle";
  } catch (const SimulationError& e) {
    EXPECT_EQ(e.field(), "trajectory");
    EXPECT_NE(std::string(e.what()).find("t = "), std::string::npos);
  }
}

TEST(Simulation, ControllerParamChangeAppliesToOneJoint) {
  Simulation sim(default_model(), {}, circle());
  sim.apply(SetControllerParam{"k1", 30.0, 1});
  EXPECT_EQ(sim.controller(0).param("k1"), 40.0);
  EXPECT_EQ(sim.controller(1).param("k1"), 30.0);
}

TEST(Simulation, AFaultStopsTheLoopCleanly) {
  Simulation sim(default_model(), {}, circle(), "pid");
  Disturbance shove;
  shove.channel = DisturbanceChannel::motor_torque;
  shove.profile = DisturbanceProfile::step;
  shove.duration = 10.0;
  shove.force = Vec3(5.0, -5.0, 0.0);  // far beyond τ_max: tears the platform over
  sim.apply(AddDisturbance{shove});
  int steps = 0;
  while (sim.step() && steps < 5000) ++steps;
  ASSERT_TRUE(sim.fault().has_value());
  EXPECT_EQ(*sim.fault(), Fault::out_of_workspace);
  EXPECT_NE(sim.fault_limit(), Reach::ok);
  EXPECT_TRUE(sim.state().position.allFinite());
  const double t = sim.time();
  EXPECT_FALSE(sim.step());
  EXPECT_EQ(sim.time(), t);
}

TEST(Simulation, ResetReturnsToTheStart) {
  Simulation sim(default_model(), {}, circle());
  for (int k = 0; k < 300; ++k) sim.step();
  EXPECT_GT(sim.controller(2).rules().size(), 0u);
  sim.reset();
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_EQ(sim.controller(2).rules().size(), 0u);
  EXPECT_LE((sim.pose().tool - Vec3(0.03, 0, 0.40)).norm(), 1e-12);
}

TEST(Simulation, MeasuredLoopTimeFeedsTheController) {
  SimulationConfig config;
  config.loop_timing = LoopTiming::measured;
  Simulation sim(default_model(), config, circle());
  sim.step();
  sim.step();
  EXPECT_GT(sim.last_sample().loop_time, 0.0);
  EXPECT_LT(sim.last_sample().loop_time, 0.1);
}

}  // namespace
}  // namespace psplab
