// DGFNC at its defaults against the PID at its defaults where a class pushes the robot
// (docs/dgfnc-defaults.md): both challenge files (assets/challenges/) and the push scenarios
// assets/scenarios/push-*.json (other trajectories, push directions and magnitudes up to 60 N, payload
// changes between the pushes), each run headless with only the controller swapped. DGFNC must end
// every run without a fault and with a lower tool-error RMS and a lower maximum than the PID.
#include <gtest/gtest.h>

#include <iostream>

#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

/// The score of `file` (relative to the source tree) run with `controller` instead of its own.
json score(const std::string& file, const json& controller) {
  const std::filesystem::path path = std::string(PSPLAB_SOURCE_DIR) + "/" + file;
  json scenario = read_json_file(path, "scenario");
  scenario["controller"] = controller;
  return run_scenario(parse_scenario(scenario, path.parent_path()), std::nullopt)["score"];
}

class PushChallenge : public testing::TestWithParam<std::string> {};

TEST_P(PushChallenge, DgfncBeatsThePidOnRmsAndMaximumWithoutAFault) {
  const json dgfnc = score(GetParam(), {{"kind", "dgfnc"}});
  const json pid = score(GetParam(), {{"kind", "pid"}});
  std::cout << GetParam() << ": DGFNC " << dgfnc["tool_error_rms_mm"] << " / " << dgfnc["tool_error_max_mm"]
            << " mm, PID " << pid["tool_error_rms_mm"] << " / " << pid["tool_error_max_mm"] << " mm (RMS / max)\n";
  EXPECT_TRUE(dgfnc["fault"].is_null()) << dgfnc["fault"];
  EXPECT_LT(dgfnc["tool_error_rms_mm"].get<double>(), pid["tool_error_rms_mm"].get<double>());
  EXPECT_LT(dgfnc["tool_error_max_mm"].get<double>(), pid["tool_error_max_mm"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Files, PushChallenge,
                         testing::Values("assets/challenges/circle-pushes.json", "assets/challenges/helix-payload.json",
                                         "assets/scenarios/push-eight.json", "assets/scenarios/push-helix.json",
                                         "assets/scenarios/push-point.json", "assets/scenarios/push-fast-circle.json"),
                         [](const testing::TestParamInfo<std::string>& file) {
                           std::string name = std::filesystem::path(file.param).stem().string();
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace psplab
