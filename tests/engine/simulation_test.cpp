#include "engine/simulation.hpp"

#include <gtest/gtest.h>

#include "engine/trajectory_blend.hpp"
#include "tests/engine/sample_expect.hpp"
#include "tests/engine/simulation_testing.hpp"

namespace psplab {
namespace {

std::shared_ptr<const RobotModel> default_model() { return std::make_shared<const RobotModel>(); }
std::shared_ptr<const Trajectory> circle() { return std::make_shared<const Circle>(); }

using sample_expect::bits;
using sample_expect::expect_same_sample;
using simulation_testing::busy_simulation;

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

TEST(Simulation, ADisturbanceStartsAndEndsOnceAndIsDroppedWhenFinished) {
  Simulation sim(default_model(), {}, circle(), "pid");
  Disturbance push;
  push.force = Vec3(5, 0, 0);
  push.start = 0.010;
  push.duration = 0.005;
  sim.apply(AddDisturbance{push});
  ASSERT_EQ(sim.disturbances().size(), 1u);
  std::vector<std::pair<std::int64_t, DisturbanceEvent>> events;
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(sim.step());
    for (const DisturbanceEvent& e : sim.last_disturbance_events()) events.emplace_back(sim.last_sample().step, e);
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].first, 10);  // first step with t ≥ 10 ms
  EXPECT_TRUE(events[0].second.started);
  EXPECT_EQ(events[1].first, 15);  // t = 15 ms is the first step after [10, 15) ms
  EXPECT_FALSE(events[1].second.started);
  EXPECT_EQ(events[1].second.id, 1u);
  EXPECT_TRUE(sim.disturbances().empty());  // the step no longer carries it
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

TEST(Simulation, ANonFiniteControllerOutputFaultsTheStepAndKeepsTheLastGoodSample) {
  Simulation sim(default_model(), {}, circle(), "dgfnc");
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim.step());
  const Sample good = sim.last_sample();
  const RobotState state = sim.state();
  sim.apply(SetControllerParam{"h", 1e-308});  // inside the schema, but u = Σ ξΓ / h overflows
  sim.apply(SetControllerParam{"D1", 10.0});
  int steps = 0;
  while (sim.step() && steps < 1000) ++steps;
  ASSERT_TRUE(sim.fault().has_value()) << "ran " << steps << " steps with h = 1e-308";
  EXPECT_EQ(*sim.fault(), Fault::non_finite);
  EXPECT_EQ(sim.fault_limit(), Reach::ok);
  const Sample& last = sim.last_sample();
  for (const Vec3* v : {&last.torque, &last.u_fnn, &last.u_smc, &last.surface, &last.tool_actual})
    EXPECT_TRUE(v->allFinite()) << v->transpose();
  EXPECT_TRUE(sim.state().position.allFinite());
  if (steps == 0) {
    EXPECT_EQ(last.step, good.step) << "the faulted step wrote nothing";
    EXPECT_EQ(sim.state().position, state.position);
  }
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

TEST(Simulation, ACopyFedTheMeasuredComputeTimesOfARunStepsAsThatRunBitForBit) {
  SimulationConfig config;
  config.loop_timing = LoopTiming::measured;
  Simulation original(default_model(), config, circle());
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(original.step());
  Simulation replay(original);
  std::vector<Sample> recorded;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(original.step());
    recorded.push_back(original.last_sample());
  }
  for (const Sample& s : recorded) {
    ASSERT_TRUE(replay.step());
    replay.set_last_compute_time(s.compute_time);
    expect_same_sample(replay.last_sample(), s);
    if (::testing::Test::HasFailure()) FAIL() << "the replay departs at step " << s.step;
  }
  EXPECT_GT(original.controller(0).rules().size(), 0u);
}

TEST(Simulation, TheComputeTimeSetIsTheNextStepsDeltaTInCt) {
  SimulationConfig config;
  config.loop_timing = LoopTiming::measured;
  Simulation learning(default_model(), config, circle()), slow(default_model(), config, circle());
  for (int k = 0; k < 300; ++k) {
    slow.set_last_compute_time(1e-3);  // beyond t_max = 0.9 ms: C_t < 0, no rule may be added
    ASSERT_TRUE(learning.step());
    slow.step();  // without rules the robot may sag out of reach: what matters is that none is added
  }
  EXPECT_EQ(slow.last_sample().loop_time, 1e-3);
  EXPECT_EQ(slow.controller(0).rules().size(), 0u);
  EXPECT_GT(learning.controller(0).rules().size(), 0u);
  for (const double bad : {-1e-6, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(slow.set_last_compute_time(bad), SimulationError) << bad;
}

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

}  // namespace
}  // namespace psplab
