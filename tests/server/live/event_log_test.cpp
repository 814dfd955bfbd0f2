#include "server/live/event_log.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

/// Appends events 1..n to `log`.
void append_events(EventLog& log, std::uint64_t n) {
  for (std::uint64_t seq = 1; seq <= n; ++seq) {
    Event e;
    e.seq = seq;
    e.step = static_cast<std::int64_t>(10 * seq);
    log.append(e);
  }
}

TEST(EventLog, ReturnsTheEventsFromTheAskedSeqInOrder) {
  EventLog log(8);
  EXPECT_EQ(log.last_seq(), 0u);
  append_events(log, 5);
  EXPECT_EQ(log.last_seq(), 5u);
  const EventBatch b = log.since(3, 100);
  ASSERT_EQ(b.events.size(), 3u);
  EXPECT_EQ(b.events[0].seq, 3u);
  EXPECT_EQ(b.events[2].step, 50);
  EXPECT_EQ(b.missed, 0u);
  EXPECT_EQ(b.next_seq, 6u);
}

TEST(EventLog, SinceZeroMeansFromTheFirst) {
  EventLog log(8);
  append_events(log, 2);
  EXPECT_EQ(log.since(0, 100).events.front().seq, 1u);
}

TEST(EventLog, AtMostMaxEventsAndTheSeqToContinueFrom) {
  EventLog log(8);
  append_events(log, 6);
  const EventBatch first = log.since(1, 4);
  ASSERT_EQ(first.events.size(), 4u);
  EXPECT_EQ(first.next_seq, 5u);
  const EventBatch rest = log.since(first.next_seq, 4);
  ASSERT_EQ(rest.events.size(), 2u);
  EXPECT_EQ(rest.events[0].seq, 5u);
}

TEST(EventLog, EventsThatLeftTheRingAreCountedAsMissed) {
  EventLog log(4);
  append_events(log, 10);  // 7..10 are kept
  const EventBatch b = log.since(2, 100);
  EXPECT_EQ(b.missed, 5u);
  ASSERT_EQ(b.events.size(), 4u);
  EXPECT_EQ(b.events[0].seq, 7u);
  EXPECT_EQ(b.events[3].seq, 10u);
}

TEST(EventLog, TheSeqAfterTheLastGivesNothingYet) {
  EventLog log(4);
  append_events(log, 3);
  const EventBatch b = log.since(4, 100);
  EXPECT_TRUE(b.events.empty());
  EXPECT_EQ(b.missed, 0u);
  EXPECT_FALSE(b.reset);
  EXPECT_EQ(b.next_seq, 4u);
}

TEST(EventLog, ASeqBeyondThatResetsTheReaderToTheNextLiveEvent) {
  EventLog log(4);
  append_events(log, 3);
  const EventBatch b = log.since(2147483647, 100);
  EXPECT_TRUE(b.events.empty());
  EXPECT_TRUE(b.reset);
  EXPECT_EQ(b.next_seq, 4u);
}

}  // namespace
}  // namespace psplab::live
