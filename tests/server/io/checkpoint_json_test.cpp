#include "server/io/checkpoint_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <set>
#include <string>

#include "engine/trajectory_blend.hpp"
#include "server/io/json_input.hpp"
#include "tests/engine/sample_expect.hpp"
#include "tests/engine/simulation_testing.hpp"

namespace psplab {
namespace {

using nlohmann::json;
using sample_expect::expect_same_sample;

std::shared_ptr<const RobotModel> model() { return std::make_shared<const RobotModel>(); }

/// The circle as scenarios start it: left from rest over a ramp-in.
std::shared_ptr<const Trajectory> ramped_circle() {
  return std::make_shared<const RampIn>(std::make_unique<Circle>(), 0.5);
}

Disturbance disturbance(DisturbanceChannel channel, DisturbanceProfile profile, double start, const Vec3& force) {
  Disturbance d;
  d.channel = channel;
  d.profile = profile;
  d.start = start;
  d.force = force;
  if (profile != DisturbanceProfile::impulse) d.duration = std::numeric_limits<double>::infinity();
  return d;
}

void run(Simulation& sim, int steps) {
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(sim.step()) << "step " << k;
}

// --- the simulations to checkpoint -------------------------------------------------------------

Simulation pid_with_a_pending_push() {
  Simulation sim(model(), {}, ramped_circle(), "pid");
  sim.apply(SetControllerParam{"kp", 0.25, -1});
  sim.apply(AddDisturbance{disturbance(DisturbanceChannel::tool_force, DisturbanceProfile::impulse, 0.6, {3, 0, 0})});
  run(sim, 400);
  return sim;
}

Simulation smc_with_noise() {
  Simulation sim(model(), {}, ramped_circle(), "smc");
  sim.apply(SetControllerParam{"D1", 0.03, 1});
  sim.apply(SetSensorNoise{{1e-5, 1e-4}});
  run(sim, 400);
  return sim;
}

Simulation sofnn_pruning() {
  Simulation sim(model(), {}, ramped_circle(), "sofnn");
  run(sim, 1500);
  return sim;
}

/// DGFNC warm-started from two rules per joint away from where it tracks, then 3 s of learning.
Simulation dgfnc_learned() {
  Simulation sim(model(), {}, ramped_circle(), "dgfnc");
  RuleSet warm{{{.centre = {0.05, 20.0}, .width = {2, 2}, .weight = 0.01, .firing = 0.5},
                {.centre = {-0.05, -20.0}, .width = {2, 2}, .weight = -0.002}},
               2e-6};
  sim.apply(LoadRules{{warm, warm, warm}});
  run(sim, 3000);
  EXPECT_GT(sim.controller(0).rules().size(), warm.rules.size()) << "DGFNC should have grown rules";
  return sim;
}

/// Every kind of change scheduled ahead of the checkpoint, one of them refused when it comes.
Simulation every_change_pending() {
  Simulation sim(model(), {}, ramped_circle(), "dgfnc");
  run(sim, 200);
  const RuleSet rules{{{.centre = {0.0, 0.0}, .width = {2, 2}, .weight = 0.004, .firing = 0.25}}, 1e-5};
  PointParams aside;
  aside.position = Vec3(0.01, -0.01, 0.39);
  Disturbance late = disturbance(DisturbanceChannel::tool_force, DisturbanceProfile::impulse, 0.35, {2, 0, 0});
  late.duration = 0.2;
  sim.schedule(0.25, SetPayload{1.0});
  sim.schedule(0.26, SetFriction{1e-4, 0.004});
  sim.schedule(0.27, SetFault{Vec3(1, 1, 0.95)});
  sim.schedule(0.28, SetSensorNoise{{2e-5, 2e-4}});
  sim.schedule(0.29, SetControllerParam{"kp", 1.0, -1});  // no parameter of DGFNC: refused
  sim.schedule(0.30, AddDisturbance{late});               // starts after it is added
  sim.schedule(0.31, AddDisturbance{
                         disturbance(DisturbanceChannel::motor_torque, DisturbanceProfile::step, 0.0, {0.001, 0, 0})});
  sim.schedule(0.32, SetControllerParam{"k2", 350.0, 2});
  sim.schedule(0.33, SetControllerPreset{"paper", 0});
  sim.schedule(0.34, LoadRules{{rules, rules, rules}});
  sim.schedule(0.36, SetTrajectory{std::make_shared<const Point>(aside), 0.3});
  sim.schedule(0.40, RemoveDisturbance{1});
  sim.schedule(0.45, ClearDisturbances{});
  sim.schedule(0.50, SetController{"smc"});
  sim.schedule(0.50, SetControllerPreset{"default", -1});
  return sim;
}

/// A robot torn out of its workspace by a motor torque far beyond τ_max: a faulted simulation.
Simulation faulted_out_of_workspace() {
  Simulation sim(model(), {}, ramped_circle(), "pid");
  sim.apply(
      AddDisturbance{disturbance(DisturbanceChannel::motor_torque, DisturbanceProfile::step, 0.05, {5.0, -5.0, 0.0})});
  for (int k = 0; k < 5000 && sim.step(); ++k) {
  }
  EXPECT_EQ(sim.fault(), Fault::out_of_workspace);
  return sim;
}

/// DGFNC stopped by an output that overflowed (h at the edge of its range): the last good sample and
/// state stay, and so does what the controllers learned on the way.
Simulation faulted_non_finite() {
  Simulation sim(model(), {}, ramped_circle(), "dgfnc");
  run(sim, 100);
  sim.apply(SetControllerParam{"h", 1e-308, -1});
  sim.apply(SetControllerParam{"D1", 10.0, -1});
  for (int k = 0; k < 1000 && sim.step(); ++k) {
  }
  EXPECT_EQ(sim.fault(), Fault::non_finite);
  return sim;
}

struct Case {
  const char* name;
  Simulation (*build)();
  int steps_after;  ///< steps run on both after the round trip
};

const Case kCases[] = {
    {"dgfnc_busy", simulation_testing::busy_simulation, 1500},
    {"pid_with_a_pending_push", pid_with_a_pending_push, 800},
    {"smc_with_noise", smc_with_noise, 800},
    {"sofnn_pruning", sofnn_pruning, 1000},
    {"dgfnc_learned", dgfnc_learned, 1000},
    {"every_change_pending", every_change_pending, 600},
    {"faulted_out_of_workspace", faulted_out_of_workspace, 400},
    {"faulted_non_finite", faulted_non_finite, 200},
};

/// checkpoint → JSON → text → JSON → checkpoint → a simulation on a model of the checkpoint's robot.
Simulation through_json(const Simulation& sim) {
  const std::string text = checkpoint_to_json(sim.checkpoint()).dump();
  const SimulationCheckpoint back = checkpoint_from_json(json::parse(text));
  Simulation restored(std::make_shared<const RobotModel>(back.robot), back);
  EXPECT_EQ(checkpoint_to_json(restored.checkpoint()).dump(), text) << "the restored simulation's checkpoint differs";
  return restored;
}

/// The checkpoint without the wall-clock times, the only fields in which two runs may differ.
json without_wall_clock(const Simulation& sim) {
  json j = checkpoint_to_json(sim.checkpoint());
  j.erase("last_compute_time");
  j["sample"].erase("compute_time");
  return j;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class CheckpointRoundTrip : public ::testing::TestWithParam<Case> {};

INSTANTIATE_TEST_SUITE_P(CheckpointJson, CheckpointRoundTrip, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& c) { return std::string(c.param.name); });

// Both step on with every Sample field equal bit for bit; a faulted pair stops alike, and once reset
// (back to the warm start, the nominal plant, the seed) runs on alike.
TEST_P(CheckpointRoundTrip, TheRestoredSimulationStepsOnBitForBit) {
  Simulation original = GetParam().build();
  Simulation restored = through_json(original);
  bool reset = false;
  for (int k = 0; k < GetParam().steps_after; ++k) {
    const bool stepped = original.step();
    ASSERT_EQ(restored.step(), stepped) << "step " << k;
    expect_same_sample(original.last_sample(), restored.last_sample());
    EXPECT_EQ(original.last_changes(), restored.last_changes());
    EXPECT_EQ(original.last_events(), restored.last_events());
    if (!stepped && !reset) {
      EXPECT_EQ(original.fault_text(), restored.fault_text());
      original.reset();
      restored.reset();
      reset = true;
    }
    if (::testing::Test::HasFailure()) FAIL() << "the restored simulation departs at step " << k;
  }
  EXPECT_EQ(without_wall_clock(original), without_wall_clock(restored));
}

TEST(CheckpointJson, WritesVersionOneAndEveryMember) {
  const json j = checkpoint_to_json(simulation_testing::busy_simulation().checkpoint());
  EXPECT_EQ(j["version"], 1);
  EXPECT_TRUE(j["trajectory"].contains("transition"));
  EXPECT_EQ(j["requested_trajectory"]["kind"], "helix");
  EXPECT_EQ(j["requested_trajectory"]["ramp_in"], 0.5);
  EXPECT_FALSE(j["disturbances"][0].contains("duration")) << "an endless step leaves its duration out";
  EXPECT_EQ(j["conditions"]["payload"], 1.5);
  EXPECT_EQ(j["fault"], nullptr);
  EXPECT_EQ(j["controllers"][0]["kind"], "dgfnc");
  EXPECT_TRUE(j["controllers"][0]["learned"]["rules"][0].contains("firing"));
}

TEST(CheckpointJson, WritesEveryKindOfPendingChange) {
  const json timeline = checkpoint_to_json(every_change_pending().checkpoint())["timeline"];
  std::set<std::string> kinds;
  for (const json& entry : timeline)
    for (auto it = entry.begin(); it != entry.end(); ++it)
      if (it.key() != "time" && it.key() != "transition") kinds.insert(it.key());
  EXPECT_EQ(kinds,
            (std::set<std::string>{"clear_disturbances", "controller", "controller_param", "disturbance", "fault",
                                   "friction", "noise", "payload", "remove_disturbance", "rules", "trajectory"}));
  EXPECT_EQ(timeline.size(), 15u);
}

// --- refused input -------------------------------------------------------------------------------

json small_checkpoint() {
  Simulation sim(model(), {}, ramped_circle(), "pid");
  sim.apply(AddDisturbance{disturbance(DisturbanceChannel::tool_force, DisturbanceProfile::impulse, 1.0, {1, 0, 0})});
  sim.schedule(0.5, SetPayload{1.0});
  run(sim, 50);
  return checkpoint_to_json(sim.checkpoint());
}

std::string field_of(const json& j, const std::string& path = "") {
  try {
    checkpoint_from_json(j, path);
  } catch (const InputError& e) {
    return e.field();
  }
  return "accepted";
}

TEST(CheckpointJson, BadInputIsRefusedNamingTheField) {
  const json good = small_checkpoint();
  ASSERT_EQ(field_of(good), "accepted");
  json bad = good;
  bad.erase("state");
  EXPECT_EQ(field_of(bad), "state");
  EXPECT_EQ(field_of(bad, "checkpoint"), "checkpoint.state");
  bad = good;
  bad["steps"] = "50";
  EXPECT_EQ(field_of(bad), "steps");
  bad = good;
  bad["conditions"]["payload"] = 25;
  EXPECT_EQ(field_of(bad), "conditions.payload");
  bad = good;
  bad["extra"] = 1;
  EXPECT_EQ(field_of(bad), "extra");
  bad = good;
  bad["controllers"][1]["params"].erase("kp");
  EXPECT_EQ(field_of(bad), "controllers[1].params.kp");
  bad = good;
  bad["controllers"][1]["params"]["kd"] = 0;
  EXPECT_EQ(field_of(bad), "controllers[1].params.kd");
  bad = good;
  bad["controllers"][0]["learned"]["rules"] = json::array({{{"centre", {0, 0}}, {"width", {1, 1}}, {"weight", 0}}});
  EXPECT_EQ(field_of(bad), "controllers[0].learned.rules") << "PID holds no rules";
  bad = good;
  bad["disturbances"][0].erase("duration");  // the reader's default would shorten it silently
  EXPECT_EQ(field_of(bad), "disturbances[0].duration");
  bad = good;
  bad["noise"]["counter"] = "xyz";
  EXPECT_EQ(field_of(bad), "noise.counter");
  bad = good;
  bad["noise"]["spare"] = std::nan("");
  EXPECT_EQ(field_of(bad), "noise.spare");
  bad = good;
  bad["fault_limit"] = "far";
  EXPECT_EQ(field_of(bad), "fault_limit");
  bad = good;
  bad["timeline"][0]["payload"] = -1;
  EXPECT_EQ(field_of(bad), "timeline[0].payload");
  bad = good;
  bad["trajectory"] = {
      {"transition", {{"from", good["trajectory"]}, {"from_time", 0.0}, {"to", good["trajectory"]}, {"duration", -1}}}};
  EXPECT_EQ(field_of(bad), "trajectory.transition.duration");
}

TEST(CheckpointJson, AnotherVersionIsRefused) {
  json v2 = small_checkpoint();
  v2["version"] = 2;
  try {
    checkpoint_from_json(v2);
    FAIL() << "version 2 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "version");
    EXPECT_NE(std::string(e.what()).find("got 2"), std::string::npos) << e.what();
  }
}

// --- what JSON cannot hold -----------------------------------------------------------------------

/// A trajectory of a kind the formats do not know.
class Spiral final : public Trajectory {
 public:
  std::string_view kind() const override { return "spiral"; }
  ToolSample sample(double) const override { return {Vec3(0, 0, 0.4), Vec3::Zero(), Vec3::Zero()}; }
  double coverage_time() const override { return 0; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<Spiral>(); }
};

std::string unwritable_field(const SimulationCheckpoint& c) {
  try {
    checkpoint_to_json(c);
  } catch (const CheckpointError& e) {
    return e.field();
  }
  return "written";
}

TEST(CheckpointJson, WhatJsonCannotHoldIsRefusedWhenWritten) {
  Simulation sim(model(), {}, ramped_circle(), "dgfnc");
  run(sim, 300);
  const SimulationCheckpoint good = sim.checkpoint();
  ASSERT_FALSE(good.controllers[0].learned.rules.empty());
  SimulationCheckpoint bad = good;
  bad.controllers[0].learned.rules[0].weight = std::nan("");  // what a non-finite fault may leave
  EXPECT_EQ(unwritable_field(bad), "controllers[0].learned.rules[0].weight");
  bad = good;
  bad.disturbances.push_back(disturbance(DisturbanceChannel::tool_force, DisturbanceProfile::impulse, 1, {1, 0, 0}));
  bad.disturbances.back().duration = std::numeric_limits<double>::infinity();  // an endless impulse
  EXPECT_EQ(unwritable_field(bad), "disturbances[0].duration");
  bad = good;
  bad.requested_trajectory = std::make_shared<const Spiral>();
  EXPECT_EQ(unwritable_field(bad), "requested_trajectory");
  EXPECT_EQ(unwritable_field(good), "written");
}

}  // namespace
}  // namespace psplab
