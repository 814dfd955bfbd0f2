#include "server/live/doorbell.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace psplab::live {
namespace {

using namespace std::chrono_literals;

TEST(Doorbell, ARingWakesASleeperLongBeforeItsTimeout) {
  Doorbell bell;
  std::atomic<bool> item{false};
  std::atomic<bool> woke{false};
  std::thread consumer([&] {
    while (!item.load()) bell.wait(10s, [&] { return item.load(); });
    woke.store(true);
  });
  std::this_thread::sleep_for(50ms);  // asleep by now
  const auto t0 = std::chrono::steady_clock::now();
  item.store(true);
  bell.ring();
  consumer.join();
  EXPECT_TRUE(woke.load());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "woken by the ring, not the 10 s timeout";
}

TEST(Doorbell, AReadyConsumerDoesNotSleepAndATimeoutEndsASleepWithoutARing) {
  Doorbell bell;
  const auto t0 = std::chrono::steady_clock::now();
  bell.wait(10s, [] { return true; });
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  const auto t1 = std::chrono::steady_clock::now();
  bell.wait(20ms, [] { return false; });
  EXPECT_GE(std::chrono::steady_clock::now() - t1, 15ms);
  bell.ring();  // nobody sleeps: nothing happens
}

TEST(Doorbell, NoItemIsMissedBetweenTheLookAndTheSleep) {  // a lost wake-up would hang for 10 s each
  Doorbell bell;
  std::atomic<int> produced{0}, consumed{0};
  constexpr int kItems = 20000;
  std::thread consumer([&] {
    while (consumed.load() < kItems) {
      if (consumed.load() < produced.load()) {
        consumed.fetch_add(1);
        continue;
      }
      bell.wait(10s, [&] { return consumed.load() < produced.load(); });
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kItems; ++k) {
    produced.fetch_add(1);
    bell.ring();
    if (k % 64 == 0) std::this_thread::yield();
  }
  consumer.join();
  EXPECT_EQ(consumed.load(), kItems);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 8s);
}

}  // namespace
}  // namespace psplab::live
