#include "engine/simulation.hpp"

#include <gtest/gtest.h>

#include "engine/trajectory_blend.hpp"
#include "tests/engine/sample_expect.hpp"
#include "tests/engine/simulation_testing.hpp"

namespace psplab {
namespace {

using sample_expect::bits;
using sample_expect::expect_same_sample;
using simulation_testing::busy_simulation;
using simulation_testing::default_model;

TEST(Simulation, ARestoredCheckpointStepsOnAsTheOriginalAndItsCopyDo) {
  Simulation original = busy_simulation();
  ASSERT_NE(dynamic_cast<const Transition*>(&original.trajectory()), nullptr) << "a blend in progress";
  ASSERT_GT(original.controller(0).rules().size(), 0u);
  Simulation copy(original);
  Simulation restored(default_model(), original.checkpoint());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(restored.pose().tool[i]), bits(original.pose().tool[i]));
  EXPECT_EQ(restored.next_disturbance_id(), 3u);
  for (int k = 0; k < 800; ++k) {
    ASSERT_TRUE(original.step());
    ASSERT_TRUE(copy.step());
    ASSERT_TRUE(restored.step());
    expect_same_sample(original.last_sample(), copy.last_sample());
    expect_same_sample(original.last_sample(), restored.last_sample());
    EXPECT_EQ(original.last_changes(), restored.last_changes());
    EXPECT_EQ(original.last_events(), restored.last_events());
    EXPECT_EQ(original.last_disturbance_events(), restored.last_disturbance_events());
    if (::testing::Test::HasFailure()) FAIL() << "the restored simulation departs at step " << k;
  }
  EXPECT_EQ(restored.controller(1).param("k1"), 35.0);
  EXPECT_EQ(restored.controller(2).export_rules(), original.controller(2).export_rules());
}

TEST(Simulation, ACheckpointIsRefusedNamingTheFieldThatDoesNotFit) {
  const SimulationCheckpoint good = busy_simulation().checkpoint();
  ASSERT_EQ(good.disturbances.size(), 2u);
  ASSERT_EQ(good.timeline.size(), 2u);
  const auto field_of = [](const SimulationCheckpoint& c, std::shared_ptr<const RobotModel> model = default_model()) {
    try {
      Simulation restored(std::move(model), c);
    } catch (const SimulationError& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  RobotParams heavier;
  heavier.platform_mass = 2.0;
  EXPECT_EQ(field_of(good, std::make_shared<const RobotModel>(heavier)), "robot");
  SimulationCheckpoint bad = good;
  bad.state.time += 1e-3;
  EXPECT_EQ(field_of(bad), "state.time");
  bad = good;
  bad.trajectory = nullptr;
  EXPECT_EQ(field_of(bad), "trajectory");
  bad = good;
  bad.trajectory_origin = good.state.time + 1;
  EXPECT_EQ(field_of(bad), "trajectory_origin");
  bad = good;
  bad.controllers[1].params.front().second = -5;
  EXPECT_EQ(field_of(bad), "controllers[1].params." + good.controllers[1].params.front().first);
  bad = good;
  bad.conditions.payload_mass = 30;
  EXPECT_EQ(field_of(bad), "conditions.payload");
  bad = good;
  bad.disturbances[1].id = good.disturbances[0].id;
  EXPECT_EQ(field_of(bad), "disturbances[1].id");
  bad = good;
  bad.disturbances[0].duration = 0;
  EXPECT_EQ(field_of(bad), "disturbances[0].duration");
  bad = good;
  bad.next_disturbance_id = 1;
  EXPECT_EQ(field_of(bad), "next_disturbance_id");
  bad = good;
  std::swap(bad.timeline[0], bad.timeline[1]);
  EXPECT_EQ(field_of(bad), "timeline[1].time");
  bad = good;
  bad.fault_limit = Reach::tilt;
  EXPECT_EQ(field_of(bad), "fault_limit");
  EXPECT_EQ(field_of(good), "accepted");
}

TEST(Simulation, ACheckpointCarriesTheLastComputeTimeIntoTheNextStepsDeltaT) {
  SimulationConfig config;
  config.loop_timing = LoopTiming::measured;
  Simulation original(default_model(), config, simulation_testing::circle());
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(original.step(1e-6 * (k % 5)));
  ASSERT_TRUE(original.step(3.25e-5));
  const SimulationCheckpoint c = original.checkpoint();
  EXPECT_EQ(c.last_compute_time, 3.25e-5);
  EXPECT_EQ(c.sample.compute_time, 3.25e-5);
  Simulation restored(default_model(), c);
  ASSERT_TRUE(original.step(0.0));
  ASSERT_TRUE(restored.step(0.0));
  EXPECT_EQ(restored.last_sample().loop_time, 3.25e-5);
  expect_same_sample(original.last_sample(), restored.last_sample());
  SimulationCheckpoint bad = c;
  bad.last_compute_time = -1e-9;
  EXPECT_THROW(Simulation(default_model(), bad), SimulationError);
}

TEST(Simulation, NoCheckpointIsTakenBetweenTheHalvesOfAStep) {
  Simulation sim = busy_simulation();
  ASSERT_TRUE(sim.step_control());
  EXPECT_THROW(sim.checkpoint(), std::logic_error) << "half a step is no state to continue from";
  ASSERT_TRUE(sim.step_plant(0.0));
  EXPECT_NO_THROW(sim.checkpoint());
}

}  // namespace
}  // namespace psplab
