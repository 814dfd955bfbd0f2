// The shipped scenarios against their bars (the same numbers `psplab run` reports).
#include "server/batch/scenario_run.hpp"

#include "server/io/rules_json.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/server/io/sample_testing.hpp"

namespace psplab {
namespace {

using nlohmann::json;

json run(const std::string& name) {
  return run_scenario(load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/" + name + ".json"),
                      std::nullopt);
}

const json& window(const json& summary, const std::string& name) {
  for (const json& w : summary["windows"])
    if (w["name"] == name) return w;
  throw std::runtime_error("no window " + name);
}

class Scenarios : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { circle_ = new json(run("circle-dgfnc")); }
  static void TearDownTestSuite() { delete circle_; }
  static json* circle_;
};
json* Scenarios::circle_ = nullptr;

TEST_F(Scenarios, CircleDgfncTracksInTheMicrometreRange) {
  const json& s = *circle_;
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_LE(window(s, "steady")["tool_error_rms_mm"].get<double>(), 0.010);
  EXPECT_LE(window(s, "start")["tool_error_max_mm"].get<double>(), 0.1) << "the smooth start has no undershoot";
  for (int r : s["rules"]["final"]) EXPECT_LE(r, 25);
  EXPECT_LE(s["rules"]["last_change_time"].get<double>(), 2.0) << "R constant after t = 2 s";
  for (double t : s["torque"]["max_abs"]) EXPECT_LE(t, 0.5);
}

TEST_F(Scenarios, DgfncBeatsPidByAtLeastHalf) {
  const json pid = run("circle-pid");
  const double ratio = window(*circle_, "steady")["tool_error_rms_mm"].get<double>() /
                       window(pid, "steady")["tool_error_rms_mm"].get<double>();
  EXPECT_LE(ratio, 0.5);
}

TEST_F(Scenarios, SmcAloneCannotHoldThePlatform) {
  const json smc = run("circle-smc");
  EXPECT_GT(window(smc, "steady")["tool_error_rms_mm"].get<double>(), 10.0);
}

TEST_F(Scenarios, WarmStartHalvesTheInitialError) {
  const json warm = run("circle-warmstart");
  EXPECT_LE(window(warm, "start")["tool_error_max_mm"].get<double>(),
            0.5 * window(*circle_, "start")["tool_error_max_mm"].get<double>());
}

TEST_F(Scenarios, PayloadStepAndPushRecoverWithinOneSecond) {
  for (const char* name : {"payload-step", "push"}) {
    const json s = run(name);
    ASSERT_EQ(s["disturbance_responses"].size(), 1u) << name;
    const json& r = s["disturbance_responses"][0];
    EXPECT_TRUE(r["recovered"].get<bool>()) << name;
    EXPECT_LE(r["recovery_time_s"].get<double>(), 1.0) << name;
    EXPECT_GT(r["peak_error_mm"].get<double>(), 0.0) << name;
  }
}

int total_pruned(const json& summary) {
  int pruned = 0;
  for (int p : summary["rules"]["pruned"]) pruned += p;
  return pruned;
}

TEST(ScenarioRun, SofnnPrunesRulesFromThePapersStartAndDgfncDoesNot) {
  Scenario sofnn = load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/circle-sofnn-pruning.json");
  sofnn.trajectory = load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/paper-circle.json").trajectory;
  EXPECT_GT(total_pruned(run_scenario(sofnn, std::nullopt)), 0);
  EXPECT_EQ(total_pruned(run("paper-circle")), 0);
}

TEST_F(Scenarios, HelixDgfncTracksThroughBothTurnArounds) {
  const json s = run("helix-dgfnc");
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_LE(window(s, "steady")["tool_error_rms_mm"].get<double>(), 0.010);
  EXPECT_LE(window(s, "turns")["tool_error_rms_mm"].get<double>(), 0.010);
  for (int r : s["rules"]["final"]) EXPECT_LE(r, 3);
}

TEST(ScenarioRun, PaperScenariosShowTheJumpStart) {
  // No bars (docs/dgfnc-startup.md): the undershoot of the paper's Fig. 6, the helix sinking, and a
  // warm start that shrinks the undershoot against its own cold start.
  const json circle = run("paper-circle");
  EXPECT_GT(window(circle, "start")["tool_error_max_mm"].get<double>(), 0.2);
  const json helix = run("paper-helix");
  EXPECT_FALSE(helix["completed"].get<bool>());
  const json warm = run("paper-warmstart");
  EXPECT_LT(window(warm, "start")["tool_error_max_mm"].get<double>(),
            window(circle, "start")["tool_error_max_mm"].get<double>());
}

TEST(ScenarioRun, WritesSamplesSummaryAndLoadableRules) {
  const auto dir = std::filesystem::temp_directory_path() / "psplab-run-test";
  std::filesystem::remove_all(dir);
  Scenario s = load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/circle-dgfnc.json");
  s.duration = 0.5;
  s.decimation = 5;
  run_scenario(s, dir);
  std::ifstream csv(dir / "samples.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, sample_fields_csv_header());
  int rows = 0;
  for (std::string line; std::getline(csv, line);) {
    const auto cells = testing::split_csv_line(line);
    ASSERT_EQ(cells.size(), kSampleFieldCount) << line;
    EXPECT_EQ(std::stod(cells[sample_field_index("step")]), 5 * rows) << "decimation 5";
    EXPECT_EQ(cells[sample_field_index("robot")], "0") << "the main robot";
    EXPECT_GT(std::stod(cells[sample_field_index("wall_ns")]), 0) << "stamped when written";
    ++rows;
  }
  EXPECT_EQ(rows, 100);
  std::ifstream rules_file(dir / "rules.json");
  const auto rules = parse_rule_sets(json::parse(rules_file), "rules");
  EXPECT_GT(rules[2].rules.size(), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
}

TEST(ScenarioRun, TheObserverSeesEveryStep) {
  const Scenario s = parse_scenario(
      json::parse(R"({"duration": 0.05, "trajectory": {"kind": "circle"}, "controller": {"kind": "pid"}})"), ".");
  long steps = 0;
  double last_time = -1;
  const json summary = run_scenario(s, std::nullopt, [&](const Simulation& sim) {
    EXPECT_GT(sim.last_sample().time, last_time);
    last_time = sim.last_sample().time;
    ++steps;
  });
  EXPECT_EQ(steps, summary["steps"].get<long>());
  EXPECT_EQ(steps, 50);
}

}  // namespace
}  // namespace psplab
