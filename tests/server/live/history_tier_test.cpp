#include "server/live/history_tier.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace psplab::live {
namespace {

/// A held row that names its step in its tool error.
HistoryRow row_of(std::int64_t step) {
  HistoryRow r;
  r.tool_error = static_cast<float>(step);
  r.flags = kRowHeld;
  return r;
}

std::vector<std::int64_t> steps_of(const HistoryTier& tier, std::int64_t from = 0, std::int64_t to = INT64_MAX) {
  std::vector<TierRow> rows;
  tier.copy(from, to, rows);
  std::vector<std::int64_t> steps;
  for (const TierRow& r : rows) {
    EXPECT_EQ(r.row.tool_error, static_cast<float>(r.step)) << "the row of its step";
    steps.push_back(r.step);
  }
  return steps;
}

TEST(HistoryTier, KeepsTheStepsOfItsStrideOldestFirst) {
  HistoryTier tier(100, 8);
  EXPECT_EQ(tier.bytes(), 8 * sizeof(HistoryRow));
  for (std::int64_t step = 0; step < 500; ++step) tier.push(step, row_of(step));
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{0, 100, 200, 300, 400}));
  EXPECT_EQ(steps_of(tier, 150, 400), (std::vector<std::int64_t>{200, 300})) << "from ≤ step < to";
  EXPECT_EQ(steps_of(tier, 100, 101), (std::vector<std::int64_t>{100}));
  EXPECT_FALSE(tier.push(450, row_of(450))) << "not on the stride";
  EXPECT_FALSE(tier.push(300, row_of(300))) << "not after the newest: never a step twice";
  EXPECT_FALSE(tier.push(400, row_of(400)));
}

TEST(HistoryTier, WrapsAroundKeepingTheNewestCapacitySlots) {
  HistoryTier tier(1, 5);
  for (std::int64_t step = 0; step < 13; ++step) tier.push(step, row_of(step));
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{8, 9, 10, 11, 12}));
  EXPECT_EQ(tier.span(), 5u);
  EXPECT_EQ(steps_of(tier, 0, 10), (std::vector<std::int64_t>{8, 9}));
  EXPECT_EQ(tier.bytes(), 5 * sizeof(HistoryRow)) << "as much memory as when it was new";
}

TEST(HistoryTier, StepsThatNeverCameAreAGapNotStaleRows) {
  HistoryTier tier(1, 6);
  for (std::int64_t step = 0; step < 6; ++step) tier.push(step, row_of(step));
  tier.push(8, row_of(8));  // 6 and 7 were missed; their slots held 0 and 1
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{3, 4, 5, 8}));
  tier.push(100, row_of(100));  // further than the capacity: nothing older is left
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{100}));
  EXPECT_EQ(tier.span(), 1u);
}

TEST(HistoryTier, ANewRunStartsEmptyAndMayStartLower) {
  HistoryTier tier(10, 4);
  for (std::int64_t step = 0; step <= 50; step += 10) tier.push(step, row_of(step));
  tier.clear();
  EXPECT_TRUE(steps_of(tier).empty());
  EXPECT_TRUE(tier.push(0, row_of(0))) << "steps restart at 0 after a reset";
  tier.push(10, row_of(10));
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{0, 10})) << "none of the old run's rows come back";
}

TEST(HistoryTier, AForkedRunStartsAtItsStep) {
  HistoryTier tier(1, 4);
  tier.push(70'000, row_of(70'000));
  tier.push(70'001, row_of(70'001));
  EXPECT_EQ(steps_of(tier), (std::vector<std::int64_t>{70'000, 70'001}));
  EXPECT_EQ(steps_of(tier, 0, 70'001), (std::vector<std::int64_t>{70'000}));
}

TEST(HistoryTier, RefusesAnEmptyShape) {
  EXPECT_THROW(HistoryTier(0, 4), std::invalid_argument);
  EXPECT_THROW(HistoryTier(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace psplab::live
