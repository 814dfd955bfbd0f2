#include "server/live/scenario_start.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

/// The field a posted scenario is refused at ("" when it is accepted).
std::string refused_field(const json& posted) {
  static const Scenario running = parse_live_scenario(testing::circle_scenario(), {});
  try {
    parse_live_scenario(posted, {".", std::nullopt, &running});
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

json with(const char* pointer, json value) {
  json j = testing::circle_scenario();
  j[json::json_pointer(pointer)] = std::move(value);
  return j;
}

TEST(ScenarioStart, APostedScenarioKeepsTheSessionsRobotAndControlRate) {
  EXPECT_EQ(refused_field(testing::circle_scenario()), "");
  EXPECT_EQ(refused_field(with("/robot", {{"home", 0.25}})), "") << "the defaults, spelled out";
  EXPECT_EQ(refused_field(with("/robot", {{"payload_mass", 1.0}})), "robot.payload_mass");
  EXPECT_EQ(refused_field(with("/simulation/control_period", 0.002)), "simulation.control_period");
  EXPECT_EQ(refused_field(with("/simulation/substeps", 2)), "") << "the robots' own settings may change";
  EXPECT_EQ(refused_field(with("/simulation/one_step", false)), "simulation.one_step")
      << "every period in substeps would cost the loop up to `substeps` times what its robots were budgeted";
  EXPECT_EQ(refused_field(with("/simulation/one_step", true)), "");
}

TEST(ScenarioStart, APostedScenarioReadsNoServerFileAndLearnsBriefly) {
  EXPECT_EQ(refused_field(with("/warm_start", {{"rules_file", "/etc/passwd"}})), "warm_start.rules_file");
  EXPECT_EQ(refused_field(with("/warm_start", {{"learn_for", kMaxPostedLearnFor + 1}})), "warm_start.learn_for");
  EXPECT_EQ(refused_field(with("/warm_start", {{"learn_for", 4}})), "");
  // the start-up scenario (psplab serve --scenario FILE) may read its rules file
  try {
    parse_live_scenario(with("/warm_start", {{"rules_file", "no-such-rules.json"}}), {});
    ADD_FAILURE() << "a missing file is an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "warm_start.rules_file");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(ScenarioStart, BadInputIsRefusedNamingTheField) {
  EXPECT_EQ(refused_field(json::array()), "scenario");
  EXPECT_EQ(refused_field(with("/trajectory/radius", 0.5)), "trajectory.radius");
  EXPECT_EQ(refused_field(with("/ghosts", json::parse(R"([{"controller": {"kind": "lqr"}}])"))),
            "ghosts[0].controller.kind");
  const json four = json::array({{{"controller", {{"kind", "pid"}}}},
                                 {{"controller", {{"kind", "pid"}}}},
                                 {{"controller", {{"kind", "pid"}}}},
                                 {{"controller", {{"kind", "pid"}}}}});
  EXPECT_EQ(refused_field(with("/ghosts", four)), "ghosts");
  EXPECT_EQ(refused_field(with("/launch", true)), "launch");
}

TEST(ScenarioStart, TheStartHoldsTheRobotsAtZeroAndTheTimelineByTime) {
  json j = testing::circle_scenario();
  j["name"] = "demo";
  j["title"] = "A demo";
  j["description"] = "what it shows";
  j["ghosts"] = json::parse(R"([{"controller": {"kind": "pid", "params": {"kp": 0.3}}}])");
  j["timeline"] = json::parse(R"([{"time": 0.4, "payload": 1.0}, {"time": 0.1, "noise": {"angle_std": 1e-5}}])");
  const ScenarioStart start = prepare_start(parse_live_scenario(j, {}), j["trajectory"]);
  EXPECT_EQ(start.info.name, "demo");
  EXPECT_EQ(start.info.title, "A demo");
  EXPECT_EQ(start.info.description, "what it shows");
  EXPECT_EQ(start.trajectory, j["trajectory"]);
  ASSERT_TRUE(start.main && start.ghosts[0]);
  EXPECT_FALSE(start.ghosts[1]);
  EXPECT_EQ(start.main->steps(), 0);
  EXPECT_EQ(start.ghosts[0]->controller(2).kind(), "pid");
  EXPECT_EQ(start.ghosts[0]->controller(2).param("kp"), 0.3);
  EXPECT_EQ(start.timeline_times, (std::vector<double>{0.1, 0.4}));
  ASSERT_EQ(start.timeline.size(), 2u);
  EXPECT_EQ(std::get<ApplyActions>(start.timeline[0]->command).actions[0].key, "noise");
  EXPECT_TRUE(start.timeline[0]->from_timeline);
}

}  // namespace
}  // namespace psplab::live
