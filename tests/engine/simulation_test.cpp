#include "engine/simulation.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <stdexcept>

#include "tests/engine/sample_expect.hpp"
#include "tests/engine/simulation_testing.hpp"

namespace psplab {
namespace {

using sample_expect::bits;
using sample_expect::expect_same_sample;
using simulation_testing::circle;
using simulation_testing::default_model;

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

// --- the compute time: the caller's, given to the step ----------------------------------------

/// A deterministic sequence of compute times [s] for step k: mostly microseconds, now and then above
/// t_max = 0.9 ms (C_t < 0: no rule may be added at the next step).
double given_time(int k) { return k % 97 == 0 ? 1.2e-3 : 1e-6 * (1 + k % 13) + 1e-9 * (k % 7); }

SimulationConfig measured_timing() {
  SimulationConfig config;
  config.loop_timing = LoopTiming::measured;
  return config;
}

void expect_same_times(const Sample& a, const Sample& b) {
  EXPECT_EQ(bits(a.loop_time), bits(b.loop_time)) << "loop_time at step " << a.step;
  EXPECT_EQ(bits(a.compute_time), bits(b.compute_time)) << "compute_time at step " << a.step;
}

TEST(Simulation, TheStepReportsTheComputeTimeItIsGivenAndTheNextStepsCtUsesIt) {
  Simulation sim(default_model(), measured_timing(), circle());
  ASSERT_TRUE(sim.step(2.5e-6));
  EXPECT_EQ(sim.last_sample().compute_time, 2.5e-6);
  EXPECT_EQ(sim.last_sample().loop_time, 0.0) << "the first step follows no timed one";
  ASSERT_TRUE(sim.step(7.75e-6));
  EXPECT_EQ(sim.last_sample().loop_time, 2.5e-6);
  EXPECT_EQ(sim.last_sample().compute_time, 7.75e-6);
  ASSERT_TRUE(sim.step());
  EXPECT_EQ(sim.last_sample().loop_time, 7.75e-6);
  EXPECT_EQ(sim.last_sample().compute_time, 0.0) << "a step not timed is given 0";
}

TEST(Simulation, TheControllerSeesExactlyTheComputeTimeGivenAsItsDeltaT) {
  // Given c at every step, measured timing is modelled timing with Δt = c (no per-rule part), bit for bit.
  // The motor-angle errors are large against E_th, so only a C_t near 0 delays a rule: c just under t_max.
  constexpr double c = 0.8999e-3;  // C_t = 1 − c/t_max ≈ 1.1e-4
  Simulation measured(default_model(), measured_timing(), circle());
  measured.set_last_compute_time(c);
  SimulationConfig constant;
  constant.loop_time_base = c;
  constant.loop_time_per_rule = 0;
  Simulation modelled(default_model(), constant, circle()), untimed(default_model(), measured_timing(), circle());
  bool differs_from_untimed = false;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(measured.step(c));
    ASSERT_TRUE(modelled.step(c));
    ASSERT_TRUE(untimed.step(0.0));
    expect_same_sample(measured.last_sample(), modelled.last_sample());
    expect_same_times(measured.last_sample(), modelled.last_sample());
    if (::testing::Test::HasFailure()) FAIL() << "departs at step " << k;
    differs_from_untimed = differs_from_untimed || measured.last_sample().rules != untimed.last_sample().rules ||
                           bits(measured.last_sample().tool_error) != bits(untimed.last_sample().tool_error);
  }
  EXPECT_TRUE(differs_from_untimed) << "the time given must matter, or this test shows nothing";
}

TEST(Simulation, TwoRunsGivenTheSameComputeTimesAreBitIdentical) {
  Simulation a(default_model(), measured_timing(), circle()), b(default_model(), measured_timing(), circle());
  for (Simulation* sim : {&a, &b}) {
    sim->apply(SetSensorNoise{{1e-4, 1e-3}});
    sim->schedule(0.3, SetPayload{1.0});
  }
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(a.step(given_time(k)));
    ASSERT_TRUE(b.step(given_time(k)));
    expect_same_sample(a.last_sample(), b.last_sample());
    expect_same_times(a.last_sample(), b.last_sample());
    EXPECT_EQ(a.last_sample().loop_time, k == 0 ? 0.0 : given_time(k - 1));
    if (::testing::Test::HasFailure()) FAIL() << "the runs depart at step " << k;
  }
  EXPECT_GT(a.controller(0).rules().size(), 0u);
}

TEST(Simulation, UnderModelledLoopTimingTheComputeTimesGivenChangeNothing) {
  Simulation untimed(default_model(), {}, circle()), timed(default_model(), {}, circle());
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(untimed.step());
    ASSERT_TRUE(timed.step(given_time(k)));
    expect_same_sample(untimed.last_sample(), timed.last_sample());  // loop_time included
    EXPECT_EQ(timed.last_sample().compute_time, given_time(k));
    if (::testing::Test::HasFailure()) FAIL() << "the runs depart at step " << k;
  }
}

TEST(Simulation, TheHalvesOfAStepStepAsStepDoes) {
  Simulation whole(default_model(), measured_timing(), circle()), halves(whole);
  for (int k = 0; k < 800; ++k) {
    ASSERT_TRUE(whole.step(given_time(k)));
    ASSERT_TRUE(halves.step_control());
    EXPECT_EQ(halves.steps(), k) << "the first half moves no time";
    ASSERT_TRUE(halves.step_plant(given_time(k)));
    expect_same_sample(whole.last_sample(), halves.last_sample());
    expect_same_times(whole.last_sample(), halves.last_sample());
    if (::testing::Test::HasFailure()) FAIL() << "the halves depart at step " << k;
  }
}

TEST(Simulation, ACopyFedTheMeasuredComputeTimesOfARunStepsAsThatRunBitForBit) {
  // The original is timed as the live loop times it: the controller's half on the steady clock.
  using Clock = std::chrono::steady_clock;
  const auto timed_step = [](Simulation& sim) {
    const auto begin = Clock::now();
    return sim.step_control() && sim.step_plant(std::chrono::duration<double>(Clock::now() - begin).count());
  };
  Simulation original(default_model(), measured_timing(), circle());
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(timed_step(original));
  Simulation given(original), corrected(original);
  std::vector<Sample> recorded;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(timed_step(original));
    recorded.push_back(original.last_sample());
  }
  EXPECT_GT(recorded.back().loop_time, 0.0) << "a measured time";
  for (const Sample& s : recorded) {
    ASSERT_TRUE(given.step(s.compute_time));  // the recorded time given to the step
    ASSERT_TRUE(timed_step(corrected));       // a replay that times itself, then takes the recorded time
    corrected.set_last_compute_time(s.compute_time);
    for (const Simulation* replay : {&given, &corrected}) {
      expect_same_sample(replay->last_sample(), s);
      expect_same_times(replay->last_sample(), s);
    }
    if (::testing::Test::HasFailure()) FAIL() << "the replay departs at step " << s.step;
  }
  EXPECT_GT(original.controller(0).rules().size(), 0u);
}

TEST(Simulation, AComputeTimeAboveTheBudgetStopsTheGrowthAtTheNextStep) {
  Simulation learning(default_model(), measured_timing(), circle()), slow(learning);
  slow.set_last_compute_time(1e-3);  // beyond t_max = 0.9 ms: C_t < 0, no rule may be added
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(learning.step(1e-6));
    slow.step(1e-3);  // without rules the robot may sag out of reach: what matters is that none is added
  }
  EXPECT_EQ(slow.last_sample().loop_time, 1e-3);
  EXPECT_EQ(slow.controller(0).rules().size(), 0u);
  EXPECT_GT(learning.controller(0).rules().size(), 0u);
}

TEST(Simulation, AComputeTimeThatIsNoTimeIsRefusedAndTheStepDoesNothing) {
  Simulation sim(default_model(), measured_timing(), circle());
  sim.schedule(0.0, SetPayload{1.0});
  for (const double bad : {-1e-6, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      sim.step(bad);
      ADD_FAILURE() << "stepped with " << bad;
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.field(), "compute_time");
    }
    EXPECT_EQ(sim.steps(), 0);
    EXPECT_EQ(sim.conditions().payload_mass, 0.5) << "the change due was not applied";
    EXPECT_THROW(sim.set_last_compute_time(bad), SimulationError) << bad;
  }
  ASSERT_TRUE(sim.step_control());
  EXPECT_THROW(sim.step_plant(-1.0), SimulationError);
  ASSERT_TRUE(sim.step_plant(1e-6)) << "the half step waits for a good time";
  EXPECT_EQ(sim.steps(), 1);
  EXPECT_EQ(sim.conditions().payload_mass, 1.0);
}

TEST(Simulation, TheHalvesOfAStepRunInTheirOrderOnly) {
  Simulation sim(default_model(), {}, circle());
  EXPECT_THROW(sim.step_plant(0.0), std::logic_error);
  ASSERT_TRUE(sim.step_control());
  EXPECT_THROW(sim.step_control(), std::logic_error);
  EXPECT_THROW(sim.step(), std::logic_error);
  ASSERT_TRUE(sim.step_plant(0.0));
  EXPECT_THROW(sim.step_plant(0.0), std::logic_error);
  ASSERT_TRUE(sim.step_control());
  sim.reset();  // leaves no half step behind
  EXPECT_EQ(sim.steps(), 0);
  EXPECT_TRUE(sim.step());
}

TEST(Simulation, AControllerHalfThatFaultsLeavesNoPlantHalfToRun) {
  Simulation sim(default_model(), {}, circle(), "dgfnc");
  sim.apply(SetControllerParam{"h", 1e-308});  // u = Σ ξΓ / h overflows once a rule has a weight
  sim.apply(SetControllerParam{"D1", 10.0});
  int steps = 0;
  while (sim.step_control() && sim.step_plant(0.0) && steps < 1000) ++steps;
  ASSERT_EQ(sim.fault(), Fault::non_finite);
  EXPECT_FALSE(sim.step_plant(0.0)) << "stopped: nothing to do, nothing thrown";
  EXPECT_FALSE(sim.step_control());
}

/// The tool positions of circle-dgfnc's first `steps` periods (the ramped-in circle) under `config`.
std::vector<Vec3> circle_tool_path(const SimulationConfig& config, int steps) {
  auto ramped = std::make_shared<const RampIn>(std::make_unique<Circle>(), 0.5);
  Simulation sim(default_model(), config, std::move(ramped), "dgfnc");
  std::vector<Vec3> path;
  for (int k = 0; k < steps; ++k) {
    EXPECT_TRUE(sim.step());
    path.push_back(sim.last_sample().tool_actual);
  }
  return path;
}

double largest_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) gap = std::max(gap, (a[k] - b[k]).norm());
  return gap;
}

TEST(Simulation, OneStepPeriodsAreAsAccurateAsFourFixedSubsteps) {
  // Against 16 fixed substeps, the default (one step where its estimate allows, else 4 substeps)
  // and 4 fixed substeps stay within 1.9 pm over the ramp-in and the learning transient.
  constexpr int kSteps = 3000;
  const std::vector<Vec3> fine = circle_tool_path({.substeps = 16, .one_step = false}, kSteps);
  const double fixed = largest_gap(circle_tool_path({.substeps = 4, .one_step = false}, kSteps), fine);
  const double scheme = largest_gap(circle_tool_path({}, kSteps), fine);
  EXPECT_LT(fixed, 3e-12);
  EXPECT_LT(scheme, 3e-12);
  EXPECT_GT(largest_gap(circle_tool_path({.substeps = 1}, kSteps), fine), 3e-11) << "the bound can fail";
}

}  // namespace
}  // namespace psplab
