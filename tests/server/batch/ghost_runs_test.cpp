#include "server/batch/ghost_runs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "server/batch/scenario_run.hpp"
#include "tests/server/io/sample_testing.hpp"

namespace psplab {
namespace {

using nlohmann::json;

Scenario two_robots() {
  return parse_scenario(
      json::parse(R"({"duration": 0.6, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
      "warm_start": {"learn_for": 0.2},
      "ghosts": [{"controller": {"kind": "pid", "params": {"kp": 0.3}}}, {"controller": {"kind": "smc"}}],
      "timeline": [{"time": 0.1, "payload": 1.0}, {"time": 0.2, "controller_param": {"name": "k1", "value": 30}},
                   {"time": 0.3, "disturbance": {"channel": "tool_force", "profile": "impulse",
                                                 "force": [5, 0, 0], "duration": 0.02}}]})"),
      ".");
}

TEST(GhostRuns, AGhostIsTheScenarioWithItsControllerAndNoControllerActions) {
  const Scenario g = ghost_scenario(two_robots(), 0);
  EXPECT_EQ(g.controller, "pid");
  EXPECT_EQ(g.controller_params, (std::vector<std::pair<std::string, double>>{{"kp", 0.3}}));
  EXPECT_EQ(g.warm_start.learn_for, 0.0) << "fresh controllers";
  ASSERT_EQ(g.timeline.size(), 2u);
  EXPECT_EQ(g.timeline[0].action.key, "payload");
  EXPECT_EQ(g.timeline[1].action.key, "disturbance");
  EXPECT_TRUE(g.ghosts.empty());
  EXPECT_EQ(ghost_scenario(two_robots(), 1).controller, "smc");
}

TEST(GhostRuns, EachGhostIsRunAndSummarised) {
  const Scenario s = two_robots();
  const json runs = run_ghosts(s, std::nullopt);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["ghost"], 1);
  EXPECT_EQ(runs[0]["controller"]["kind"], "pid");
  EXPECT_EQ(runs[0]["controller"]["params"]["kp"], 0.3);
  EXPECT_EQ(runs[1]["controller"]["kind"], "smc");
  const json alone = run_scenario(ghost_scenario(s, 0), std::nullopt);
  EXPECT_EQ(runs[0]["summary"]["windows"], alone["windows"]);
  EXPECT_EQ(runs[0]["summary"]["steps"], 600);
  EXPECT_NE(runs[0]["summary"]["windows"], run_scenario(s, std::nullopt)["windows"]) << "not the main robot's run";
}

TEST(GhostRuns, AGhostsSamplesCarryItsRobotId) {
  const auto dir = std::filesystem::temp_directory_path() / "psplab-ghost-runs-test";
  std::filesystem::remove_all(dir);
  Scenario s = two_robots();
  s.duration = 0.05;
  run_ghosts(s, dir);
  for (int ghost : {1, 2}) {
    std::ifstream csv(dir / ("ghost-" + std::to_string(ghost)) / "samples.csv");
    std::string header, line;
    ASSERT_TRUE(std::getline(csv, header));
    EXPECT_EQ(header, sample_fields_csv_header());
    int rows = 0;
    for (; std::getline(csv, line); ++rows)
      EXPECT_EQ(testing::split_csv_line(line).at(sample_field_index("robot")), std::to_string(ghost)) << line;
    EXPECT_GT(rows, 0);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace psplab
