#pragma once
// What the tests of the simulation share (simulation_test, simulation_changes_test,
// simulation_checkpoint_test, and server/io/checkpoint_json's): the default model and circle, and a
// simulation in the middle of everything its state holds.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "engine/simulation.hpp"
#include "engine/trajectory_blend.hpp"

namespace psplab::simulation_testing {

inline std::shared_ptr<const RobotModel> default_model() { return std::make_shared<const RobotModel>(); }
inline std::shared_ptr<const Trajectory> circle() { return std::make_shared<const Circle>(); }

/// DGFNC at t = 0.6 s with sensor noise, a changed payload, friction and fault, an endless platform
/// wrench and a sine torque still to come, learned rules, a blend from the ramped-in circle onto a
/// ramped-in helix in progress, and two changes scheduled for 0.8 s and 1 s.
inline Simulation busy_simulation() {
  constexpr double kEndless = std::numeric_limits<double>::infinity();
  auto circle = std::make_shared<const RampIn>(std::make_unique<Circle>(), 0.5);
  Simulation sim(std::make_shared<const RobotModel>(), {}, std::move(circle), "dgfnc");
  sim.apply(SetSensorNoise{{2e-5, 2e-4}});
  sim.apply(SetPayload{1.5});
  sim.apply(SetFriction{2e-4, 0.007});
  sim.apply(SetFault{Vec3(1.0, 0.95, 0.9)});
  sim.apply(AddDisturbance{{.channel = DisturbanceChannel::platform_wrench,
                            .profile = DisturbanceProfile::step,
                            .start = 0.2,
                            .duration = kEndless,
                            .force = Vec3(1, 0, 0),
                            .moment = Vec3(0, 0.05, 0)}});
  sim.apply(AddDisturbance{{.channel = DisturbanceChannel::motor_torque,
                            .profile = DisturbanceProfile::sine,
                            .start = 0.7,
                            .duration = kEndless,
                            .force = Vec3(0.002, 0, 0),
                            .frequency = 2.0}});
  sim.schedule(0.8, SetControllerParam{"k1", 35.0, 1});
  sim.schedule(1.0, SetPayload{0.8});
  for (int k = 0; k < 300; ++k) EXPECT_TRUE(sim.step());
  sim.apply(SetTrajectory{std::make_shared<const RampIn>(std::make_unique<Helix>(), 0.5), 0.5});
  for (int k = 0; k < 300; ++k) EXPECT_TRUE(sim.step());
  return sim;
}

}  // namespace psplab::simulation_testing
