#include "server/live/live_json.hpp"

#include <gtest/gtest.h>

#include "tests/server/io/sample_testing.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

TEST(LiveJson, ASampleIsEveryFieldOfTheTableByName) {
  const StampedSample x = psplab::testing::distinct_sample();
  const json j = sample_json(x);
  ASSERT_EQ(j.size(), kSampleFieldCount);
  const auto values = sample_values(x);
  for (std::size_t i = 0; i < kSampleFieldCount; ++i) {
    const SampleField& f = kSampleFieldTable[i];
    ASSERT_TRUE(j.contains(f.name)) << f.name;
    EXPECT_EQ(j[f.name].get<double>(), values[i]) << f.name;
    EXPECT_EQ(j[f.name].is_number_integer(), f.whole) << f.name << ": whole fields are integers";
  }
  EXPECT_EQ(j["tool_y"], x.sample.tool_actual.y());
  EXPECT_EQ(j["rules_3"], 6);
  EXPECT_EQ(j["saturated"], 5);
}

TEST(LiveJson, ASampleCanBeNarrowedToNamedFields) {
  StampedSample x;
  x.robot = 2;
  x.sample.step = 9;
  const std::vector<std::string> fields = {"tool_error", "nonsense"};
  EXPECT_EQ(sample_json(x, fields), json::parse(R"({"robot": 2, "step": 9, "tool_error": 0.0})"));
}

TEST(LiveJson, StateConfigAndViewOfASession) {
  LiveSession s(testing::paused_config());
  s.start();
  testing::ok(s, StepN{3});
  testing::ok(s, testing::command(
                     s, R"({"op": "disturbance", "channel": "tool_force", "profile": "step", "force": [1, 0, 0]})"));
  const json state = state_json(s.state());
  EXPECT_EQ(state["step"], 3);
  EXPECT_EQ(state["paused"], true);
  EXPECT_EQ(state["speed"], "max");
  EXPECT_EQ(state["robots"][0]["sample"]["step"], 2);
  const json config = config_json(s);
  EXPECT_EQ(config["session"], s.id());
  EXPECT_EQ(config["simulation"]["loop_timing"], "modelled");
  EXPECT_EQ(config["trajectory"]["kind"], "circle");
  EXPECT_EQ(config["robots"][0]["controller"]["kind"], "dgfnc");
  EXPECT_EQ(config["robots"][0]["controller"]["params"].size(), 3u);
  const json view = view_json(*s.view(), s.state().time);
  ASSERT_EQ(view["disturbances"].size(), 1u);
  EXPECT_EQ(view["disturbances"][0]["id"], 1);
  EXPECT_EQ(view["disturbances"][0]["end"], nullptr);  // endless step
  EXPECT_EQ(view["disturbances"][0]["active"], true);
  EXPECT_EQ(view["conditions"]["fault"], json::array({1.0, 1.0, 1.0}));
}

TEST(LiveJson, RobotDescriptionHoldsTheGeometry) {
  const RobotModel model;
  const json d = robot_description_json(model);
  EXPECT_EQ(d["base_points"].size(), 3u);
  EXPECT_EQ(d["arm_directions"].size(), 3u);
  EXPECT_EQ(d["stroke"], json::array({0.05, 0.45}));
  EXPECT_EQ(d["tool_offset"], 0.15);
  EXPECT_NEAR(d["base_points"][0][0].get<double>(), 0.2, 1e-12);
}

TEST(LiveJson, MetricsHistogramsHaveOneCountMoreThanBounds) {
  LoopCounters c;
  c.record_jitter(30'000);
  const json m = metrics_json(c.snapshot());
  EXPECT_EQ(m["jitter"]["counts"].size(), m["jitter"]["bounds_s"].size() + 1);
  EXPECT_EQ(m["jitter"]["count"], 1);
  EXPECT_EQ(m["jitter"]["counts"][5], 1);
  EXPECT_EQ(m["realtime_priority"], false);
}

}  // namespace
}  // namespace psplab::live
