#include "server/live/session_history.hpp"

#include <gtest/gtest.h>

#include "tests/server/live/history_testing.hpp"

namespace psplab::live {
namespace {

using testing::contiguous;
using testing::RingSource;

/// Steps `source`'s robots `seconds` of simulated time at 1 kHz, polling every 250 steps.
void run_for(SessionHistory& history, RingSource& source, double seconds) {
  std::vector<StampedSample> scratch;
  for (int k = 0; k < static_cast<int>(seconds * 4); ++k) {
    for (const RobotId r : source.robots()) source.step(r, 250);
    history.poll(source, scratch);
  }
}

TEST(HistoryLayout, FullRateAndEveryHundredthStepAtOneMillisecond) {
  const HistoryLayout l = HistoryLayout::for_period(1e-3);
  EXPECT_EQ(l.fine_stride, 1);
  EXPECT_EQ(l.coarse_stride, 100);
  EXPECT_EQ(l.fine_rows, 61'000u) << "60 s and a second for the poll's lag";
  EXPECT_EQ(l.coarse_rows, 6'010u) << "600 s and a second";
  EXPECT_EQ(l.robot_bytes(), 67'010u * 56u);
}

TEST(HistoryLayout, EveryControlPeriodKeepsItsSpansWithinTheBudget) {
  for (double period = 1e-4; period <= 0.1 + 1e-12; period *= 1.09) {
    const HistoryLayout l = HistoryLayout::for_period(period);
    ASSERT_LE((1 + kMaxGhosts) * l.robot_bytes(), kHistoryBudgetBytes) << period;
    const double fine_row = period * static_cast<double>(l.fine_stride);
    const double coarse_row = period * static_cast<double>(l.coarse_stride);
    EXPECT_GE(fine_row, kFineRowPeriod - 1e-12) << period;
    EXPECT_LT(fine_row, std::max(2 * kFineRowPeriod, period + 1e-12)) << "as fine as the budget allows at " << period;
    EXPECT_EQ(l.coarse_stride % l.fine_stride, 0) << period;
    EXPECT_GE(static_cast<double>(l.fine_rows) * fine_row, kFineSeconds) << period;
    EXPECT_GE(static_cast<double>(l.coarse_rows) * coarse_row, kCoarseSeconds) << period;
  }
  EXPECT_EQ(HistoryLayout::for_period(1e-4).fine_stride, 10) << "1e-3 / 1e-4 is 10, not 11";
}

TEST(SessionHistory, RecordsEachRobotFineAndCoarse) {
  RingSource source;
  source.begin_run(kMainRobot);
  SessionHistory history(1e-3);
  EXPECT_EQ(history.bytes(), 0u) << "nothing allocated before a robot appears";
  run_for(history, source, 3);
  const HistoryCopy c = history.copy(kMainRobot, 0);
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.next_step, 3000);
  ASSERT_EQ(c.fine.size(), 3000u);
  EXPECT_TRUE(contiguous(c.fine, 1));
  EXPECT_EQ(c.fine.front().step, 0);
  ASSERT_EQ(c.coarse.size(), 30u);
  EXPECT_TRUE(contiguous(c.coarse, 100)) << "decimated: every 100th step";
  EXPECT_EQ(c.coarse.back().step, 2900);
  EXPECT_EQ(c.coarse[5].row.rules[0], 500 % 7) << "the row of its step";
  EXPECT_EQ(history.copy(kMainRobot, 2990).fine.size(), 10u) << "from a step";
  EXPECT_FALSE(history.copy(5, 0).found);
  EXPECT_EQ(history.missed(), 0u);
}

TEST(SessionHistory, StaysWithinTheBudgetWithEveryGhostAndWrapsAround) {
  RingSource source;
  for (RobotId r = 0; r <= kMaxGhosts; ++r) source.begin_run(r);
  SessionHistory history(1e-3);
  run_for(history, source, 1);
  const std::size_t full = history.bytes();
  EXPECT_EQ(full, (1 + kMaxGhosts) * HistoryLayout::for_period(1e-3).robot_bytes());
  EXPECT_LE(full, kHistoryBudgetBytes);
  run_for(history, source, 80);  // more than the fine tier holds
  EXPECT_EQ(history.bytes(), full) << "the rings wrapped around in the memory they had";
  for (RobotId r = 0; r <= kMaxGhosts; ++r) {
    const HistoryCopy c = history.copy(r, 0);
    ASSERT_EQ(c.fine.size(), 61'000u) << r;
    EXPECT_EQ(c.fine.back().step, 80'999);
    EXPECT_EQ(c.fine.front().step, 81'000 - 61'000) << "the newest 61 s";
    EXPECT_TRUE(contiguous(c.fine, 1));
    EXPECT_EQ(c.coarse.size(), 810u) << "all 81 s every 100 steps (it holds 601 s)";
  }
}

TEST(SessionHistory, AResetStartsTheHistoryOverWithTheRun) {
  RingSource source;
  source.begin_run(kMainRobot);
  SessionHistory history(1e-3);
  run_for(history, source, 5);
  source.begin_run(kMainRobot, 0);  // a reset: steps from 0 again
  source.step(kMainRobot, 1234);
  std::vector<StampedSample> scratch;
  history.poll(source, scratch);
  const HistoryCopy c = history.copy(kMainRobot, 0);
  ASSERT_EQ(c.fine.size(), 1234u) << "none of the old run's rows";
  EXPECT_EQ(c.fine.front().step, 0);
  EXPECT_EQ(c.next_step, 1234);
  EXPECT_EQ(c.coarse.size(), 13u);
}

TEST(SessionHistory, AResetThatRanPastTheOldStepIsStillANewRun) {
  RingSource source(1u << 14);
  source.begin_run(kMainRobot);
  SessionHistory history(1e-3);
  run_for(history, source, 1);  // recorded up to step 999
  source.begin_run(kMainRobot, 0);
  source.step(kMainRobot, 5000);  // the new run passed step 1000 before the poll (unlimited speed)
  std::vector<StampedSample> scratch;
  history.poll(source, scratch);
  const HistoryCopy c = history.copy(kMainRobot, 0);
  ASSERT_EQ(c.fine.size(), 5000u);
  EXPECT_EQ(c.fine.front().step, 0) << "the new run from its start, not from step 1000";
  EXPECT_TRUE(contiguous(c.fine, 1));
}

TEST(SessionHistory, AGhostsHistoryGoesWithItAndANewGhostStartsAtItsStep) {
  RingSource source;
  source.begin_run(kMainRobot);
  source.begin_run(1);
  SessionHistory history(1e-3);
  run_for(history, source, 1);
  const std::size_t two = history.bytes();
  source.remove(1);
  source.begin_run(2, 1000);  // added at step 1000
  run_for(history, source, 1);
  EXPECT_FALSE(history.copy(1, 0).found);
  EXPECT_EQ(history.bytes(), two) << "ghost 1's rows freed, ghost 2's allocated";
  const HistoryCopy c = history.copy(2, 0);
  ASSERT_EQ(c.fine.size(), 1000u);
  EXPECT_EQ(c.fine.front().step, 1000);
  source.remove(2);
  run_for(history, source, 0.25);
  EXPECT_EQ(history.bytes(), two / 2);
}

TEST(SessionHistory, SamplesTheRingOverwroteAreCountedAndLeaveAGap) {
  RingSource source(1024);
  source.begin_run(kMainRobot);
  SessionHistory history(1e-3);
  std::vector<StampedSample> scratch;
  source.step(kMainRobot, 500);
  history.poll(source, scratch);
  source.step(kMainRobot, 3000);  // the ring keeps the newest 1024 of them
  history.poll(source, scratch);
  EXPECT_EQ(history.missed(), 3000u - 1024u);
  const HistoryCopy c = history.copy(kMainRobot, 0);
  ASSERT_EQ(c.fine.size(), 500u + 1024u);
  EXPECT_EQ(c.fine[499].step, 499);
  EXPECT_EQ(c.fine[500].step, 3500 - 1024) << "a gap, no made-up rows";
}

TEST(SessionHistory, ReadsLargeBacklogsInChunks) {
  RingSource source(1u << 16);
  source.begin_run(kMainRobot);
  source.step(kMainRobot, 60'000);
  SessionHistory history(1e-3);
  std::vector<StampedSample> scratch;
  history.poll(source, scratch);
  EXPECT_EQ(history.copy(kMainRobot, 0).fine.size(), 60'000u);
  EXPECT_LE(scratch.capacity(), 8192u) << "the scratch holds one chunk, not the backlog";
}

}  // namespace
}  // namespace psplab::live
