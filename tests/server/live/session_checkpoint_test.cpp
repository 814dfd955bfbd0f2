#include "server/live/session_checkpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "server/io/json_input.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;
using testing::ok;

std::shared_ptr<const RobotModel> model_of(const LiveConfig& c) {
  return parse_live_scenario(c.scenario, {c.base_dir, c.loop_timing, nullptr}).robot;
}

/// The checkpoint of `s` now, through text as the store keeps it.
json checkpoint_text(LiveSession& s) {
  auto forked = std::make_shared<ScenarioStart>();
  const Reply r = ok(s, Fork{forked});
  SessionState state = s.state();
  state.step = r.step;
  return json::parse(session_checkpoint(*forked, state).dump());
}

TEST(SessionCheckpoint, ARestoredSessionStepsOnBitForBitWithItsGhostAndGains) {
  LiveSession original(testing::paused_config());
  original.start();
  ok(original, StepN{1500});
  ok(original,
     testing::command(original, R"({"op": "apply", "payload": 1.2, "controller_param": {"name": "k1", "value": 31}})"));
  ok(original, testing::command(original, R"({"op": "add_ghost", "controller": {"kind": "pid"}})"));
  ok(original, StepN{300});
  const json j = checkpoint_text(original);
  EXPECT_EQ(j["version"], kSessionCheckpointVersion);
  EXPECT_EQ(j["step"], 1800);
  EXPECT_EQ(j["paused"], true);
  EXPECT_EQ(j["speed"], "max");
  ASSERT_EQ(j["robots"].size(), 2u);

  const LiveConfig config = testing::paused_config();
  RestoredStart back = restore_session(j, model_of(config));
  EXPECT_EQ(back.step, 1800);
  EXPECT_TRUE(back.paused);
  LiveSession restored(config, std::move(back.start));
  restored.start();
  EXPECT_EQ(restored.state().step, 1800);
  ok(original, StepN{400});
  ok(restored, StepN{400});
  for (const RobotId robot : {kMainRobot, RobotId{1}}) {
    std::vector<StampedSample> a, b;
    original.copy_since(robot, 1800, a);
    restored.copy_since(robot, 1800, b);
    ASSERT_EQ(a.size(), 400u) << "robot " << robot;
    ASSERT_EQ(b.size(), 400u) << "robot " << robot;
    for (std::size_t k = 0; k < a.size(); ++k) testing::expect_same_sample(a[k].sample, b[k].sample);
  }
  EXPECT_EQ(restored.view()->robots[0].controller.params, original.view()->robots[0].controller.params);
}

TEST(SessionCheckpoint, GhostsKeepTheirIdsAndTheNextGhostItsNumber) {
  LiveSession original(testing::paused_config());
  original.start();
  ok(original, testing::command(original, R"({"op": "add_ghost", "controller": {"kind": "pid"}})"));
  ok(original, testing::command(original, R"({"op": "add_ghost", "controller": {"kind": "smc"}})"));
  ok(original, RemoveGhost{1});
  ok(original, StepN{20});
  const json j = checkpoint_text(original);
  EXPECT_EQ(j["next_ghost"], 3);
  const LiveConfig config = testing::paused_config();
  LiveSession restored(config, std::move(restore_session(j, model_of(config)).start));
  restored.start();
  ASSERT_EQ(restored.view()->robots.size(), 2u);
  EXPECT_EQ(restored.view()->robots[1].robot, 2) << "the ghost keeps its id";
  const Reply added = ok(restored, testing::command(restored, R"({"op": "add_ghost", "controller": {"kind": "pid"}})"));
  EXPECT_EQ(added.body["robot"], 3) << "and the next ghost is not numbered 1 or 2 again";
  json old = j;  // a file of the version before ids were kept
  old.erase("next_ghost");
  for (json& r : old["robots"]) r.erase("robot");
  LiveSession renumbered(config, std::move(restore_session(old, model_of(config)).start));
  renumbered.start();
  EXPECT_EQ(renumbered.view()->robots[1].robot, 1);
}

TEST(SessionCheckpoint, ThePendingTimelineAndTheLastSampleComeBack) {
  json scenario = testing::circle_scenario();
  scenario["timeline"] = json::parse(R"([
    {"time": 0.5, "payload": 0.4},
    {"time": 1.0, "payload": 1.5},
    {"time": 1.2, "disturbance": {"channel": "tool_force", "profile": "impulse", "force": [40, 0, 0],
                                  "duration": 0.05}}])");
  LiveSession original(testing::paused_config(scenario));
  original.start();
  ok(original, StepN{800});
  const json j = checkpoint_text(original);
  ASSERT_EQ(j["timeline"].size(), 2u) << "the entry at 0.5 s has been applied";
  EXPECT_EQ(j["timeline"][0]["time"], 1.0);
  EXPECT_EQ(j["timeline"][0]["payload"], 1.5);
  EXPECT_TRUE(j["timeline"][1].contains("disturbance"));

  const LiveConfig config = testing::paused_config(scenario);
  LiveSession restored(config, std::move(restore_session(j, model_of(config)).start));
  restored.start();
  const SessionState paused = restored.state();
  ASSERT_TRUE(paused.robots[0].latest) << "a restored paused session shows its last sample";
  EXPECT_EQ(paused.robots[0].latest->sample.step, 799);
  testing::expect_same_sample(paused.robots[0].latest->sample, original.state().robots[0].latest->sample);

  ok(original, StepN{600});
  ok(restored, StepN{600});
  std::vector<StampedSample> a, b;
  original.copy_since(kMainRobot, 800, a);
  restored.copy_since(kMainRobot, 800, b);
  ASSERT_EQ(a.size(), 600u);
  ASSERT_EQ(b.size(), 600u);
  for (std::size_t k = 0; k < a.size(); ++k) testing::expect_same_sample(a[k].sample, b[k].sample);
  double before_payload = 0, after_push = 0;  // the largest tool error in [0.8, 1.0) s and from 1.2 s on
  for (const StampedSample& x : b) {
    if (x.sample.step < 1000) before_payload = std::max(before_payload, x.sample.tool_error);
    if (x.sample.step >= 1200) after_push = std::max(after_push, x.sample.tool_error);
  }
  EXPECT_GT(after_push, 3 * before_payload) << "the 40 N push at 1.2 s reached the restored robot";
}

TEST(SessionCheckpoint, ABadDocumentIsAnInputErrorNamingTheField) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{10});
  const json good = checkpoint_text(s);
  const auto model = model_of(testing::paused_config());
  const auto field_of = [&](json j) {
    try {
      restore_session(j, model);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
      {[](json& j) { j["version"] = 2; }, "version"},
      {[](json& j) { j["step"] = 11; }, "step"},
      {[](json& j) { j["robots"][0]["slot"] = 1; }, "robots[0].slot"},
      {[](json& j) { j["robots"] = json::array(); }, "robots"},
      {[](json& j) { j["speed"] = 99; }, "speed"},
      {[](json& j) { j["extra"] = 1; }, ""},
      {[](json& j) { j["next_ghost"] = 0; }, "next_ghost"},
      {[](json& j) { j["robots"][0]["simulation"]["state"] = "x"; }, "robots[0].simulation.state"},
      {[](json& j) { j["timeline"] = 1; }, "timeline"},
      {[](json& j) { j["timeline"] = json::parse(R"([{"time": 2, "payload": 1}, {"time": 1, "payload": 2}])"); },
       "timeline[1].time"},
      {[](json& j) { j["timeline"] = json::parse(R"([{"time": 2, "payload": 99}])"); }, "timeline[0].payload"},
      {[](json& j) { j["timeline"] = json::parse(R"([{"time": 2}])"); }, "timeline[0]"},
  };
  for (const auto& [mutate, field] : cases) {
    json j = good;
    mutate(j);
    const std::string named = field_of(j);
    EXPECT_NE(named, "(accepted)") << j.dump().substr(0, 80);
    EXPECT_EQ(named.rfind(field, 0), 0u) << named << " for " << field;
  }
}

}  // namespace
}  // namespace psplab::live
