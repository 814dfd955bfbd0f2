#include "server/live/loop_parts.hpp"

#include <gtest/gtest.h>

#include "server/live/scenario_start.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

/// The parts for the circle scenario with small rings and outbox.
LoopParts circle_parts() {
  json j = testing::circle_scenario();
  j["duration"] = 10;
  return LoopParts(parse_scenario(j, "."), j["trajectory"], 1u << 6, 1u << 4);
}

TEST(LoopParts, OneRingPerRobotSlotAndTheCorePublishesIntoTheMainRobotsRing) {
  LoopParts parts = circle_parts();
  for (const auto& ring : parts.rings) {
    ASSERT_TRUE(ring);
    EXPECT_FALSE(ring->latest());
  }
  for (int k = 0; k < 3; ++k) parts.core->step(k);
  const auto latest = parts.rings[0]->latest();
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->robot, kMainRobot);
  EXPECT_FALSE(parts.rings[1]->latest()) << "no ghost, no samples in its ring";
}

TEST(LoopParts, ApplyAnswersThroughTheOutboxAndDrainEmptiesIt) {
  LoopParts parts = circle_parts();
  parts.core->step(0);
  parts.drain();
  parts.apply(Pause{});
  const auto items = parts.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::paused);
  ASSERT_TRUE(items[0].command) << "the reply rides with its event";
  EXPECT_TRUE(parts.drain().empty());
}

}  // namespace
}  // namespace psplab::live
