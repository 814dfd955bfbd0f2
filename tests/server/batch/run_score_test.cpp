// The score of a run: hand-computed cases on made-up samples, the ranking, and the shipped
// challenges (assets/challenges/) scored the same twice and consistently with their summaries.
#include "server/batch/run_score.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr double kDt = 1e-3;

/// The sample of step `k`: time k·dt, tool error `error` [m], torques `torque` [N·m].
Sample sample(long k, double error, const Vec3& torque = Vec3::Zero()) {
  Sample x;
  x.step = k;
  x.time = static_cast<double>(k) * kDt;
  x.tool_error = error;
  x.torque = torque;
  return x;
}

TEST(RunScore, ConstantErrorGivesItsRmsMaxAndItae) {
  const double e = 1e-4, duration = 2.0;  // 0.1 mm for 2 s
  RunScore score({kDt, duration, 2e-5, {}});
  for (long k = 0; k < 2000; ++k) score.add(sample(k, e));
  const json s = score.score_json();
  EXPECT_NEAR(s["tool_error_rms_mm"].get<double>(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(s["tool_error_max_mm"].get<double>(), 0.1);
  // Σ t_k·e·dt = e·dt²·N(N−1)/2 with the left samples: e·T²/2 less e·T·dt/2.
  EXPECT_NEAR(s["itae"].get<double>(), 0.1 * 1e-6 * 2000 * 1999 / 2, 1e-12);
  EXPECT_NEAR(s["itae"].get<double>(), 0.1 * duration * duration / 2, 0.1 * duration * kDt);
  EXPECT_EQ(s["control_effort"].get<double>(), 0.0);
  EXPECT_EQ(s["saturation_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(s["fault"].is_null());
  EXPECT_EQ(s["time_in_fault_s"].get<double>(), 0.0);
  EXPECT_EQ(s["recoveries"], json::array());
  EXPECT_EQ(s["duration_s"].get<double>(), duration);
}

TEST(RunScore, ConstantTorqueGivesItsEffort) {
  RunScore score({kDt, 2.0, 2e-5, {}});
  for (long k = 0; k < 2000; ++k) score.add(sample(k, 0.0, {0.1, -0.2, 0.3}));
  EXPECT_NEAR(score.score_json()["control_effort"].get<double>(), (0.01 + 0.04 + 0.09) * 2.0, 1e-12);
}

TEST(RunScore, ClippedStepsCountInSaturationTime) {
  RunScore score({kDt, 0.01, 2e-5, {}});
  for (long k = 0; k < 10; ++k) {
    Sample x = sample(k, 0.0);
    if (k == 3) x.saturated = {true, false, false};
    if (k == 4) x.saturated = {false, true, true};
    if (k == 5) x.saturated = {false, false, true};
    score.add(x);
  }
  EXPECT_NEAR(score.score_json()["saturation_time_s"].get<double>(), 3 * kDt, 1e-15) << "any motor clipped";
  EXPECT_NEAR(score.saturation_time_per_motor()[0], kDt, 1e-15);
  EXPECT_NEAR(score.saturation_time_per_motor()[1], kDt, 1e-15);
  EXPECT_NEAR(score.saturation_time_per_motor()[2], 2 * kDt, 1e-15);
}

TEST(RunScore, RecoveryIsTheTimeToTheLastStepAboveTheThresholdOrNull) {
  // Disturbances at 0.2 s (back below 20 µm from 0.35 s), at 0.5 s (never below again) and at 0.8 s
  // (never above it: recovered at once). The first response's window ends at the second.
  RunScore score({kDt, 1.0, 2e-5, {0.2, 0.5, 0.8}});
  for (long k = 0; k < 1000; ++k) {
    const bool above = (k >= 200 && k < 350) || (k >= 500 && k < 800);
    score.add(sample(k, above ? 5e-5 : 1e-6));
  }
  const json r = score.score_json()["recoveries"];
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0]["time"].get<double>(), 0.2);
  EXPECT_NEAR(r[0]["recovery_time_s"].get<double>(), 0.15, 1e-12);
  EXPECT_EQ(r[1]["time"].get<double>(), 0.5);
  EXPECT_TRUE(r[1]["recovery_time_s"].is_null()) << "above the threshold at its window's end";
  EXPECT_EQ(r[2]["recovery_time_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(score.responses()[0].peak, 5e-5);
  EXPECT_EQ(score.responses()[0].until, 0.5);
  EXPECT_EQ(score.responses()[2].until, 1.0);
}

TEST(RunScore, AFaultGivesItsTextTimeAndTimeInFault) {
  RunScore score({kDt, 2.0, 2e-5, {}});
  for (long k = 0; k < 1250; ++k) score.add(sample(k, 1e-5));
  score.set_fault("state left the workspace", 1.25);
  const json s = score.score_json();
  EXPECT_EQ(s["fault"], json({{"text", "state left the workspace"}, {"time", 1.25}}));
  EXPECT_DOUBLE_EQ(s["time_in_fault_s"].get<double>(), 0.75);
}

TEST(RunScore, AFaultedRunIsScoredUpToTheStepThatFaulted) {
  // The paper's helix from its jump start leaves the workspace (docs/dgfnc-startup.md).
  const json summary =
      run_scenario(load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/paper-helix.json"), std::nullopt);
  ASSERT_FALSE(summary["completed"].get<bool>());
  const json& s = summary["score"];
  EXPECT_EQ(s["fault"]["text"], summary["fault"]);
  EXPECT_DOUBLE_EQ(s["fault"]["time"].get<double>(), summary["steps"].get<double>() * kDt);
  EXPECT_DOUBLE_EQ(s["time_in_fault_s"].get<double>(),
                   summary["duration"].get<double>() - s["fault"]["time"].get<double>());
}

json score(double rms, double max, std::optional<double> fault_time = std::nullopt) {
  return {{"tool_error_rms_mm", rms},
          {"tool_error_max_mm", max},
          {"fault", fault_time ? json{{"text", "x"}, {"time", *fault_time}} : json(nullptr)}};
}

TEST(RunScore, RanksFaultsLastThenByRmsThenByMax) {
  const std::vector<json> best_first = {score(1.0, 2.0),      score(1.0, 3.0),      score(2.0, 0.5),
                                        score(5.0, 9.0, 4.0), score(0.1, 0.2, 1.0), score(0.2, 0.1, 1.0)};
  for (std::size_t i = 0; i < best_first.size(); ++i) {
    EXPECT_FALSE(ranks_before(best_first[i], best_first[i])) << i;
    for (std::size_t j = i + 1; j < best_first.size(); ++j) {
      EXPECT_TRUE(ranks_before(best_first[i], best_first[j])) << i << " before " << j;
      EXPECT_FALSE(ranks_before(best_first[j], best_first[i])) << j << " not before " << i;
    }
  }
  std::vector<json> shuffled = {best_first[4], best_first[2], best_first[5],
                                best_first[0], best_first[3], best_first[1]};
  std::sort(shuffled.begin(), shuffled.end(), ranks_before);
  EXPECT_EQ(shuffled, best_first);
}

std::vector<std::filesystem::path> challenge_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(PSPLAB_SOURCE_DIR) + "/assets/challenges"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RunScore, ChallengesScoreTheSameTwiceAndAgreeWithTheirSummaries) {
  const std::vector<std::filesystem::path> files = challenge_files();
  ASSERT_EQ(files.size(), 2u);
  for (const auto& file : files) {
    const Scenario s = load_scenario(file);
    const json first = run_scenario(s, std::nullopt);
    const json second = run_scenario(s, std::nullopt);
    const json& score = first["score"];
    EXPECT_EQ(score, second["score"]) << file << ": bit-identical";
    EXPECT_TRUE(first["completed"].get<bool>()) << file;
    EXPECT_TRUE(score["fault"].is_null()) << file;
    EXPECT_EQ(score["duration_s"].get<double>(), 20.0) << file;
    EXPECT_GT(score["itae"].get<double>(), 0.0) << file;
    EXPECT_GT(score["control_effort"].get<double>(), 0.0) << file;
    EXPECT_EQ(score["tool_error_max_mm"], first["tool_error_max_mm"]) << file;
    const auto all = std::find_if(first["windows"].begin(), first["windows"].end(), [&](const json& w) {
      return w["from"].get<double>() == 0 && w["to"].get<double>() == s.duration;
    });
    ASSERT_NE(all, first["windows"].end()) << file << ": a window over the whole run";
    EXPECT_EQ(score["tool_error_rms_mm"], (*all)["tool_error_rms_mm"]) << file;
    const json& responses = first["disturbance_responses"];
    ASSERT_EQ(score["recoveries"].size(), 4u) << file;
    ASSERT_EQ(responses.size(), 4u) << file;
    for (std::size_t i = 0; i < responses.size(); ++i) {
      EXPECT_EQ(score["recoveries"][i]["time"], responses[i]["time"]) << file << " " << i;
      EXPECT_EQ(score["recoveries"][i]["recovery_time_s"], responses[i]["recovery_time_s"]) << file << " " << i;
    }
  }
}

TEST(RunScore, ChallengesRunWithoutFaultUnderPid) {
  for (const auto& file : challenge_files()) {
    json j = read_json_file(file, "scenario");
    j["controller"] = {{"kind", "pid"}};
    const json summary = run_scenario(parse_scenario(j, file.parent_path()), std::nullopt);
    EXPECT_TRUE(summary["completed"].get<bool>()) << file;
    EXPECT_TRUE(summary["score"]["fault"].is_null()) << file;
  }
}

}  // namespace
}  // namespace psplab
