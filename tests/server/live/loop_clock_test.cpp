#include "server/live/loop_clock.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace psplab::live {
namespace {

TEST(LoopClock, IsTheClockOfSteadyClock) {
  const auto before = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::int64_t t = now_ns();
  const auto after = std::chrono::steady_clock::now().time_since_epoch().count();
  EXPECT_LE(before, t);
  EXPECT_LE(t, after);
}

TEST(LoopClock, WakeAtNeverWakesEarlyAndSpinsOnlyInsideItsWindow) {
  for (const std::int64_t spin : {0, 50'000, 200'000}) {
    for (int k = 0; k < 20; ++k) {
      const std::int64_t deadline = now_ns() + 1'000'000;
      const std::int64_t spun = wake_at(deadline, spin);
      const std::int64_t woke = now_ns();
      EXPECT_GE(woke, deadline) << "spin window " << spin;
      EXPECT_GE(spun, 0);
      EXPECT_LE(spun, spin + (woke - deadline)) << "polled before its window";
      if (spin == 0) {
        EXPECT_EQ(spun, 0);
      }
    }
  }
  const std::int64_t past = now_ns() - 1'000;
  EXPECT_EQ(wake_at(past, 100'000), 0) << "a deadline already gone: no sleep, no spin";
}

TEST(LoopClock, TheThreadsTimerSlackBecomesOneNanosecond) {
  std::thread t([] {
    ASSERT_TRUE(tighten_timer_slack());
    EXPECT_EQ(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0), 1);
  });
  t.join();
}

TEST(LoopClock, PinsAThreadToACpuAndKeepsTheOthersOffIt) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  const int last = cpus.back();
  std::thread t([&] {
    EXPECT_EQ(pin_thread({last}), "");
    for (int k = 0; k < 100; ++k) {
      EXPECT_EQ(sched_getcpu(), last);
      std::this_thread::yield();
    }
  });
  t.join();
  const std::vector<int> others = cpus_except(last);
  if (cpus.size() > 1) {
    EXPECT_EQ(others.size(), cpus.size() - 1);
    EXPECT_EQ(std::find(others.begin(), others.end(), last), others.end());
  } else {
    EXPECT_EQ(others, cpus) << "one CPU: nowhere else to go";
  }
  EXPECT_NE(pin_thread({100000}), "") << "a CPU that does not exist is refused with the reason";
}

}  // namespace
}  // namespace psplab::live
