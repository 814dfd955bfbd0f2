#include "server/live/compact_ticks.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

namespace psplab::live {
namespace {

TEST(CompactTicks, GivesBackWhatWentInLargeValuesToo) {
  CompactTicks ticks;
  const std::vector<std::uint32_t> in = {4000, 65534, 65535, 65536, 0, 4'000'000'000u, 12};
  for (const std::uint32_t t : in) ticks.push_back(t);
  EXPECT_EQ(ticks.size(), in.size());
  EXPECT_EQ(ticks.copy(0, in.size()), in);
  EXPECT_EQ(ticks.copy(2, 4), (std::vector<std::uint32_t>{65535, 65536}));
  EXPECT_EQ(ticks.bytes(), 7 * 2 + 3 * 16u) << "2 bytes each, and the three large ones beside";
}

TEST(CompactTicks, AgreesWithAPlainQueueThroughPushesPopsAndClears) {
  CompactTicks ticks;
  std::deque<std::uint32_t> plain;
  std::mt19937 random(7);
  for (int round = 0; round < 20'000; ++round) {
    const auto what = static_cast<std::uint32_t>(random() % 100);
    if (what < 60) {
      const auto t = static_cast<std::uint32_t>(random() % 10 == 0 ? 65'000 + random() % 1'000'000 : random() % 30'000);
      ticks.push_back(t);
      plain.push_back(t);
    } else if (what < 99) {
      if (plain.empty()) continue;
      ticks.pop_front();
      plain.pop_front();
    } else {
      ticks.clear();
      plain.clear();
    }
    ASSERT_EQ(ticks.size(), plain.size());
    if (round % 97 == 0 && !plain.empty()) {
      const std::size_t from = random() % plain.size();
      const std::size_t to = from + random() % (plain.size() - from + 1);
      ASSERT_EQ(ticks.copy(from, to), std::vector<std::uint32_t>(plain.begin() + from, plain.begin() + to))
          << "round " << round;
    }
  }
}

}  // namespace
}  // namespace psplab::live
