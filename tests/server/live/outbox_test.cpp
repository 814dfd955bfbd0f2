#include "server/live/outbox.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace psplab::live {
namespace {

/// An event of `kind` at `step`, as the simulation thread sends it.
OutItem event_at(std::int64_t step, EventKind kind = EventKind::paused) {
  OutItem item;
  item.kind = kind;
  item.step = step;
  return item;
}

/// Everything the worker would pop now.
std::vector<OutItem> drain(Outbox& outbox) {
  std::vector<OutItem> items;
  OutItem item;
  while (outbox.queue().try_pop(item)) items.push_back(std::move(item));
  return items;
}

TEST(Outbox, NumbersEventsFromOneAndLeavesRepliesUnnumbered) {
  LoopCounters counters;
  Outbox outbox(8, counters);
  outbox.send(event_at(1), true);
  outbox.send(OutItem{}, false);  // a reply
  outbox.send(event_at(2), true);
  const auto items = drain(outbox);
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0].seq, 1u);
  EXPECT_EQ(items[1].seq, 0u);
  EXPECT_EQ(items[2].seq, 2u);
  EXPECT_EQ(outbox.last_seq(), 2u);
}

TEST(Outbox, AFullQueueParksItemsInOrderUntilFlushed) {
  LoopCounters counters;
  Outbox outbox(2, counters);
  for (int k = 1; k <= 5; ++k) outbox.send(event_at(k), true);
  EXPECT_EQ(drain(outbox).size(), 2u);  // the queue's two cells; three wait in the overflow
  outbox.flush();
  auto items = drain(outbox);
  outbox.flush();
  for (OutItem& item : drain(outbox)) items.push_back(std::move(item));
  ASSERT_EQ(items.size(), 3u);
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].seq, 3 + i);
  EXPECT_EQ(counters.snapshot().events_lost, 0u);
}

TEST(Outbox, HasRoomCountsQueueCellsAndOverflowSpace) {
  LoopCounters counters;
  Outbox outbox(2, counters);
  EXPECT_TRUE(outbox.has_room(2));
  outbox.send(event_at(1), true);
  outbox.send(event_at(2), true);
  EXPECT_TRUE(outbox.has_room(1));  // the overflow buffer still has space
  EXPECT_FALSE(outbox.has_room(100000));
}

TEST(Outbox, WhenEverythingIsFullEventsAreCountedAndTheNextOneSaysHowMany) {
  LoopCounters counters;
  Outbox outbox(2, counters);
  std::size_t sent = 0;
  while (counters.snapshot().events_lost < 3) {
    outbox.send(event_at(static_cast<std::int64_t>(sent)), true);
    ++sent;
    ASSERT_LT(sent, 100000u) << "nothing was ever lost";
  }
  std::vector<OutItem> items;
  for (;;) {  // the worker takes everything that waits
    outbox.flush();
    auto batch = drain(outbox);
    if (batch.empty()) break;
    for (OutItem& item : batch) items.push_back(std::move(item));
  }
  EXPECT_EQ(items.size(), sent - 3);
  outbox.send(event_at(99, EventKind::resumed), true);
  const auto after = drain(outbox);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].kind, EventKind::events_lost);
  EXPECT_EQ(after[0].id, 3u);
  EXPECT_EQ(after[0].step, 99);
  EXPECT_EQ(after[1].kind, EventKind::resumed);
  EXPECT_EQ(after[1].seq, after[0].seq + 1);
}

}  // namespace
}  // namespace psplab::live
