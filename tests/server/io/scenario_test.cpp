#include "server/io/scenario.hpp"

#include <gtest/gtest.h>
#include <fstream>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

json minimal() {
  return json::parse(R"({"duration": 2, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"}})");
}

/// Parses and returns the InputError's field ("" if it parsed).
std::string error_field(const json& j) {
  try {
    parse_scenario(j, ".");
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(Scenario, SimulationConfigIsWrittenAsItIsRead) {
  const SimulationConfig config{.control_period = 2e-3,
                                .substeps = 3,
                                .one_step = false,
                                .integrator = Integrator::semi_implicit_euler,
                                .loop_timing = LoopTiming::measured,
                                .loop_time_base = 1e-6,
                                .loop_time_per_rule = 3e-7,
                                .noise_seed = 18446744073709551557ull};
  const json written = simulation_config_json(config);
  EXPECT_EQ(written["integrator"], "semi_implicit_euler");
  const SimulationConfig back = parse_simulation_config(json::parse(written.dump()), "simulation");
  EXPECT_EQ(simulation_config_json(back), written);
  EXPECT_EQ(back.noise_seed, config.noise_seed) << "a seed above 2^53 stays whole";
  EXPECT_FALSE(back.one_step);
}

TEST(Scenario, EveryShippedScenarioParses) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios")) {
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path());
    EXPECT_FALSE(s.name.empty());
    EXPECT_EQ(s.name, entry.path().stem().string());
    ++count;
  }
  EXPECT_GE(count, 8);
}

TEST(Scenario, DefaultsFillWhatIsLeftOut) {
  const Scenario s = parse_scenario(minimal(), ".");
  EXPECT_EQ(s.controller, "dgfnc");
  EXPECT_EQ(s.trajectory->kind(), "circle");
  EXPECT_EQ(s.simulation.substeps, 4);
  EXPECT_EQ(s.decimation, 10);
}

TEST(Scenario, BadFieldsAreNamed) {
  auto with = [](const char* patch) {
    json j = minimal();
    j.merge_patch(json::parse(patch));
    return j;
  };
  EXPECT_EQ(error_field(with(R"({"duration": -1})")), "duration");
  EXPECT_EQ(error_field(with(R"({"trajectory": {"radius": 0.5}})")), "trajectory.radius");
  EXPECT_EQ(error_field(with(R"({"trajectory": {"kind": "spiral"}})")), "trajectory.kind");
  EXPECT_EQ(error_field(with(R"({"trajectory": {"radius": 0.15}})")), "trajectory");  // unreachable
  EXPECT_EQ(error_field(with(R"({"controller": {"kind": "lqr"}})")), "controller.kind");
  EXPECT_EQ(error_field(with(R"({"controller": {"params": {"k1": 0}}})")), "controller.params.k1");
  EXPECT_EQ(error_field(with(R"({"controller": {"params": {"bogus": 1}}})")), "controller.params.bogus");
  EXPECT_EQ(error_field(with(R"({"robot": {"platform_mass": -2}})")), "robot.platform_mass");
  EXPECT_EQ(error_field(with(R"({"robot": {"wheel": 1}})")), "robot.wheel");
  EXPECT_EQ(error_field(with(R"({"simulation": {"substeps": 2.5}})")), "simulation.substeps");
  EXPECT_EQ(error_field(with(R"({"simulation": {"one_step": 1}})")), "simulation.one_step");
  EXPECT_EQ(error_field(with(R"({"typo": 1})")), "typo");
  EXPECT_EQ(error_field(with(R"({"timeline": [{"time": 1, "payload": 50}]})")), "timeline[0].payload");
  EXPECT_EQ(error_field(with(R"({"timeline": [{"time": 9, "payload": 1}]})")), "timeline[0].time");
  EXPECT_EQ(error_field(with(R"({"timeline": [{"time": 1, "explode": 1}]})")), "timeline[0].explode");
  EXPECT_EQ(error_field(with(
                R"({"timeline": [{"time": 1, "disturbance": {"channel": "tool_force", "profile": "impulse",
              "force": [1e5, 0, 0]}}]})")),
            "timeline[0].disturbance.force");
  EXPECT_EQ(error_field(with(R"({"warm_start": {"learn_for": 1, "rules_file": "x.json"}})")), "warm_start");
  EXPECT_EQ(error_field(with(R"({"output": {"windows": [{"name": "w", "from": 1, "to": 0.5}]}})")),
            "output.windows[0].to");
}

TEST(Scenario, WarmStartRulesBeyondTheControllersRMaxAreAnInputError) {
  // Found by the fuzz target: 3 rules with r_max = 2 parsed, then the run failed inside load_rules.
  const auto dir = std::filesystem::temp_directory_path() / "psplab_scenario_test_rmax";
  std::filesystem::create_directories(dir);
  json sets =
      json::array({json{{"rules", json::array()}}, json{{"rules", json::array()}}, json{{"rules", json::array()}}});
  for (int r = 0; r < 3; ++r) sets[1]["rules"].push_back({{"centre", {0, 0}}, {"width", {1, 1}}, {"weight", 0}});
  std::ofstream(dir / "rules.json") << sets.dump();
  json j = minimal();
  j["warm_start"] = {{"rules_file", "rules.json"}};
  EXPECT_NO_THROW(parse_scenario(j, dir));
  j["controller"]["params"] = {{"r_max", 2}};
  try {
    parse_scenario(j, dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "warm_start.rules_file");
    EXPECT_NE(std::string(e.what()).find("joint 1"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Scenario, ErrorMessagesGiveTheValueAndTheLimit) {
  json j = minimal();
  j["controller"]["params"] = {{"k1", -3}};
  try {
    parse_scenario(j, ".");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "controller.params.k1: must be a number in (0, 10000], got -3");
  }
}

TEST(Scenario, TimelineAndTrajectoriesParse) {
  json j = minimal();
  j["trajectory"] = json::parse(R"({"kind": "waypoints", "start": [0, 0, 0.4], "ramp_in": 0.5,
                                   "points": [{"position": [0.02, 0, 0.4], "duration": 1}]})");
  j["timeline"] = json::parse(R"([
    {"time": 0.5, "disturbance": {"channel": "platform_wrench", "profile": "sine", "force": [1, 0, 0],
        "moment": [0, 0.1, 0], "frequency": 2}},
    {"time": 1.0, "fault": [1, 0.5, 1]},
    {"time": 1.0, "controller_param": {"name": "k1", "value": 30, "joint": 1}},
    {"time": 1.5, "trajectory": {"kind": "point", "position": [0, 0, 0.38]}}])");
  const Scenario s = parse_scenario(j, ".");
  ASSERT_EQ(s.timeline.size(), 4u);
  EXPECT_TRUE(s.timeline[0].action.perturbs);
  EXPECT_FALSE(s.timeline[3].action.perturbs);
  EXPECT_EQ(std::get<AddDisturbance>(s.timeline[0].action.changes.at(0)).disturbance.profile, DisturbanceProfile::sine);
}

}  // namespace
}  // namespace psplab
