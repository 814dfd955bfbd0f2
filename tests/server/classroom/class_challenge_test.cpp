#include "server/classroom/class_challenge.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "server/classroom/refusal.hpp"

namespace psplab::classroom {
namespace {

using nlohmann::json;

json short_challenge() {
  return json::parse(R"({"name": "tiny", "title": "A tiny one", "duration": 0.3, "trajectory": {"kind": "circle"},
                         "controller": {"kind": "dgfnc"}, "timeline": [{"time": 0.1, "payload": 1.0}],
                         "output": {"recovery_threshold": 2e-5, "windows": [{"name": "all", "from": 0, "to": 0.3}]}})");
}

live::ControllerView controller(const std::string& kind, std::vector<std::pair<std::string, double>> params) {
  live::ControllerView v;
  v.kind = kind;
  for (auto& joint : v.params) joint = params;
  return v;
}

json finished(const ClassChallenge& c) {
  for (int k = 0; k < 500; ++k) {
    const json r = c.results();
    if (r["state"] == "done") return r;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return c.results();
}

TEST(ClassChallenge, AContestantsScenarioSetsItsKindAndEachJointsGainsAheadOfTheTimeline) {
  const json s = contestant_scenario(short_challenge(), controller("pid", {{"kp", 3}, {"ki", 1}}));
  EXPECT_EQ(s["controller"], json({{"kind", "pid"}}));
  EXPECT_EQ(s["simulation"]["loop_timing"], "modelled");
  ASSERT_EQ(s["timeline"].size(), 4u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(s["timeline"][j]["time"], 0.0);
    EXPECT_EQ(s["timeline"][j]["controller"]["joint"], j);
    EXPECT_EQ(s["timeline"][j]["controller"]["params"]["kp"], 3);
  }
  EXPECT_EQ(s["timeline"][3]["payload"], 1.0);
  EXPECT_EQ(s["output"], json({{"recovery_threshold", 2e-5}}));
}

TEST(ClassChallenge, ScoresRanksAndExportsEveryContestant) {
  ClassChallenge c;
  EXPECT_EQ(c.results()["state"], "none");
  c.start(short_challenge(), {{"main", "teacher", controller("dgfnc", {})},
                              {"ab", "Ada \"the first\"", controller("pid", {})},
                              {"cd", "Bob", controller("dgfnc", {{"k1", -5}})}});  // a gain out of range
  const json r = finished(c);
  ASSERT_EQ(r["state"], "done");
  EXPECT_EQ(r["scenario"]["title"], "A tiny one");
  ASSERT_EQ(r["results"].size(), 3u);
  EXPECT_EQ(r["results"][2]["name"], "Bob") << "refused gains rank last";
  EXPECT_NE(r["results"][2]["score"]["fault"]["text"].get<std::string>().find("refused"), std::string::npos);
  EXPECT_LE(r["results"][0]["score"]["tool_error_rms_mm"], r["results"][1]["score"]["tool_error_rms_mm"]);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r["results"][k]["rank"], k + 1);
  const std::string csv = c.results_csv();
  EXPECT_EQ(csv.rfind("rank,session,name,tool_error_rms_mm", 0), 0u);
  EXPECT_NE(csv.find("\"Ada \"\"the first\"\"\""), std::string::npos) << csv;
}

TEST(ClassChallenge, ASecondStartWhileScoringIsAConflict) {
  ClassChallenge c;
  json longer = short_challenge();
  longer["duration"] = 60;  // a second or so of scoring: the second start comes well before its end
  c.start(longer, {{"main", "teacher", controller("dgfnc", {})}});
  try {
    c.start(short_challenge(), {});
    ADD_FAILURE() << "accepted while scoring";
  } catch (const Refused& e) {
    EXPECT_EQ(e.refusal().reason, Reason::conflict);
    EXPECT_EQ(e.refusal().field, "scenario");
  }
  EXPECT_EQ(c.results()["state"], "running");
}

}  // namespace
}  // namespace psplab::classroom
