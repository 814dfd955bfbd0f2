#include "server/live/loop_core.hpp"

#include <gtest/gtest.h>

#include "server/live/command_json.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

/// The loop's parts for the circle scenario, driven step by step on the test's thread.
struct CoreRig : LoopParts {
  explicit CoreRig(std::size_t outbox_capacity = 1u << 12)
      : LoopParts(scenario(), testing::circle_scenario()["trajectory"], 1u << 10, outbox_capacity) {}
  static Scenario scenario() {
    json j = testing::circle_scenario();
    j["duration"] = 10;
    return parse_scenario(j, ".");
  }
  void apply(const char* text) {
    static const RobotModel model;
    LoopParts::apply(parse_command(json::parse(text), {&model, "", 0}));
  }
};

TEST(LoopCore, ACommandIsAnsweredAtTheStepBoundaryWithItsEvent) {
  CoreRig rig;
  for (int k = 0; k < 7; ++k) rig.core->step(k);
  rig.drain();
  rig.apply(R"({"op": "apply", "payload": 1.1})");
  const auto items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::change_applied);
  EXPECT_EQ(items[0].seq, rig.outbox.last_seq());
  ASSERT_TRUE(items[0].command);
  EXPECT_EQ(items[0].command->reply.step, 7);
  EXPECT_EQ(items[0].command->what, std::vector<std::string>{"payload 1.1 kg"});
  ASSERT_TRUE(items[0].command->view);
  EXPECT_EQ(items[0].command->view->conditions.payload_mass, 1.1);
  EXPECT_EQ(rig.status.step.load(), 7);
}

/// Steps until the main robot faults (at most `steps`), collecting (event, robot).
std::vector<std::pair<EventKind, RobotId>> run(CoreRig& rig, int steps) {
  std::vector<std::pair<EventKind, RobotId>> seen;
  for (int k = 0; k < steps && !rig.core->faulted(); ++k) {
    rig.core->step(k);
    for (const OutItem& item : rig.drain()) seen.emplace_back(item.kind, item.robot);
  }
  return seen;
}

TEST(LoopCore, APushOntoTheStopsIsAnnounced) {
  CoreRig rig;
  rig.apply(R"({"op": "disturbance", "channel": "platform_wrench", "profile": "step", "force": [0, 0, -1000]})");
  rig.drain();
  const auto seen = run(rig, 300);
  EXPECT_NE(std::find(seen.begin(), seen.end(), std::pair{EventKind::hard_stop, kMainRobot}), seen.end());
  EXPECT_FALSE(rig.core->faulted());
}

TEST(LoopCore, AFaultStopsTheLoopUntilReset) {
  CoreRig rig;
  rig.apply(R"({"op": "disturbance", "channel": "platform_wrench", "profile": "step", "force": [0, 0, -1000], "moment": [100, 0, 0]})");
  rig.drain();
  const auto seen = run(rig, 2000);
  EXPECT_TRUE(rig.core->faulted());
  EXPECT_TRUE(rig.status.faulted.load());
  EXPECT_NE(std::find(seen.begin(), seen.end(), std::pair{EventKind::fault, kMainRobot}), seen.end());
  EXPECT_FALSE(rig.core->step(0));
  rig.apply(R"({"op": "reset"})");
  EXPECT_FALSE(rig.core->faulted());
  EXPECT_FALSE(rig.status.faulted.load());
  EXPECT_TRUE(rig.core->step(0));
}

TEST(LoopCore, AFullOutboxKeepsEventsInOrderThenCountsTheLostOnes) {
  CoreRig rig(2);  // a 2-cell queue: the overflow buffer takes the rest
  for (int k = 0; k < 4096 + 10; ++k) rig.core->step(k);  // quiet steps emit nothing…
  std::size_t sent = 0;
  for (int k = 0; k < 4200; ++k) {  // …pauses do, one event each
    rig.apply(R"({"op": "pause"})");
    ++sent;
  }
  EXPECT_GT(rig.counters.snapshot().events_lost, 0u);
  std::uint64_t last = 0;
  std::size_t received = 0;
  for (;;) {
    rig.outbox.flush();
    auto items = rig.drain();
    if (items.empty()) break;
    for (const OutItem& item : items) {
      if (item.seq == 0) continue;
      EXPECT_EQ(item.seq, last + 1);
      last = item.seq;
      ++received;
    }
  }
  EXPECT_LT(received, sent);
  // the next event tells how many were lost
  rig.apply(R"({"op": "resume"})");
  rig.outbox.flush();
  const auto items = rig.drain();
  ASSERT_FALSE(items.empty());
  EXPECT_EQ(items[0].kind, EventKind::events_lost);
  EXPECT_EQ(items[0].id, rig.counters.snapshot().events_lost);
}

}  // namespace
}  // namespace psplab::live
