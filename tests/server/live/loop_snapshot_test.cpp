#include "server/live/loop_snapshot.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

Simulation sim_of(const char* kind) {
  return Simulation(std::make_shared<const RobotModel>(), {}, std::make_shared<const Circle>(), kind);
}

TEST(LoopSnapshot, EveryKindFitsTheFixedStorage) {
  for (const std::string_view kind : controller_kinds())
    EXPECT_LE(make_controller(kind)->param_specs().size(), kMaxControllerParams) << kind;
}

TEST(LoopSnapshot, HoldsEachJointsValuesAndGivesThemBackAsTheControllerView) {
  Simulation sim = sim_of("dgfnc");
  sim.apply(SetControllerParam{"k1", 33, 2});
  for (int k = 0; k < 20; ++k) sim.step();
  RobotSnapshot r;
  take_snapshot(sim, 7, r);
  EXPECT_TRUE(r.present);
  EXPECT_EQ(r.robot, 7);
  EXPECT_EQ(r.steps, 20);
  EXPECT_EQ(r.time, sim.time());
  EXPECT_EQ(r.fault, Fault::none);
  const ControllerView v = controller_view(r);
  EXPECT_EQ(v.kind, "dgfnc");
  for (int j = 0; j < 3; ++j) {
    const JointController& c = sim.controller(j);
    ASSERT_EQ(v.params[j].size(), c.param_specs().size());
    for (const auto& [name, value] : v.params[j]) EXPECT_EQ(value, c.param(name)) << name << " on joint " << j;
  }
  EXPECT_EQ(v.params[2][0], std::make_pair(std::string("k1"), 33.0));
  EXPECT_NE(v.params[0][0].second, 33.0);
}

TEST(LoopSnapshot, RuleSetsAreEachJointsExport) {
  Simulation sim = sim_of("dgfnc");
  for (int k = 0; k < 300; ++k) sim.step();  // learns rules
  const auto sets = rule_sets(sim);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(sets[j].rules.size(), sim.controller(j).rules().size());
    EXPECT_EQ(sets[j].integral, sim.controller(j).export_rules().integral);
  }
  EXPECT_FALSE(sets[0].rules.empty());
}

}  // namespace
}  // namespace psplab::live
