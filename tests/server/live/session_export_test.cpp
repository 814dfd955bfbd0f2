#include "server/live/session_export.hpp"

#include <gtest/gtest.h>

#include "server/io/scenario.hpp"
#include "server/live/loop_snapshot.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

Simulation circle_sim() {
  return Simulation(std::make_shared<const RobotModel>(), {}, std::make_shared<const Circle>(), "dgfnc");
}

/// The baseline of `sim` on a circle, as the worker writes it from the loop's snapshot.
json baseline_of(const Simulation& sim) {
  RobotSnapshot r;
  take_snapshot(sim, kMainRobot, r);
  return export_baseline(sim.model().params(), sim.config(), {{"kind", "circle"}}, controller_view(r), rule_sets(sim));
}

Action action(const char* key, json value) {
  Action a;
  a.key = key;
  a.value = std::move(value);
  return a;
}

TEST(SessionExport, TheBaselineCarriesEveryJointsParamsAndRulesOnlyWhenWarm) {
  Simulation sim = circle_sim();
  sim.apply(SetControllerParam{"k1", 30, 1});
  json b = baseline_of(sim);
  ASSERT_EQ(b["timeline"].size(), 3u);  // cold: no rules entry
  EXPECT_EQ(b["timeline"][1]["controller"]["joint"], 1);
  EXPECT_EQ(b["timeline"][1]["controller"]["params"]["k1"], 30);
  EXPECT_EQ(b["controller"]["kind"], "dgfnc");
  for (int k = 0; k < 300; ++k) sim.step();  // learns rules
  b = baseline_of(sim);
  ASSERT_EQ(b["timeline"].size(), 4u);
  EXPECT_TRUE(b["timeline"][3].contains("rules"));
}

TEST(SessionExport, TheRecordKeepsWhatReachedTheMainRobotAtItsStep) {
  SessionRecord record;
  record.restart(baseline_of(circle_sim()));
  record.add(1234, 1e-3, {action("payload", 1.0)}, kMainRobot);
  record.add(1500, 1e-3, {action("controller", {{"params", {{"kp", 0.3}}}}), action("payload", 2.0)},
             2);  // a ghost's controller
  const json s = record.scenario(2000, 1e-3, "live-x");
  EXPECT_EQ(s["name"], "live-x");
  EXPECT_EQ(s["duration"], 2000 * 1e-3);
  const json& tl = s["timeline"];
  ASSERT_EQ(tl.size(), 5u);
  EXPECT_EQ(tl[3]["time"].get<double>(), 1234 * 1e-3);  // exactly step · period
  EXPECT_EQ(tl[4], json({{"time", 1500 * 1e-3}, {"payload", 2.0}}));
  const Scenario parsed = parse_scenario(s, ".");
  EXPECT_EQ(parsed.timeline.size(), 5u);
  EXPECT_EQ(record.scenario(0, 1e-4, "x")["duration"], 1e-3);  // the parser's minimum
}

}  // namespace
}  // namespace psplab::live
