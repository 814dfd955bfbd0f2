#include "server/net/heavy_work.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

namespace psplab::net {
namespace {

using namespace std::chrono_literals;

TEST(HeavyWork, RunsJobsOnItsOwnThread) {
  HeavyWork heavy(1, 4);
  std::promise<std::thread::id> ran;
  ASSERT_TRUE(heavy.try_post([&] { ran.set_value(std::this_thread::get_id()); }));
  auto on = ran.get_future();
  ASSERT_EQ(on.wait_for(5s), std::future_status::ready);
  EXPECT_NE(on.get(), std::this_thread::get_id());
}

TEST(HeavyWork, AtCapacityTheNextJobIsRefusedAndCounted) {
  HeavyWork heavy(1, 2);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> done{0};
  const auto blocked = [&] {
    released.wait();
    ++done;
  };
  ASSERT_TRUE(heavy.try_post(blocked));  // running
  ASSERT_TRUE(heavy.try_post(blocked));  // waiting
  EXPECT_FALSE(heavy.try_post(blocked)) << "two under way: full";
  EXPECT_EQ(heavy.refused(), 1u);
  EXPECT_EQ(heavy.under_way(), 2u);
  release.set_value();
  for (int k = 0; k < 500 && heavy.under_way() > 0; ++k) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(done, 2);
  EXPECT_EQ(heavy.under_way(), 0u);
  EXPECT_TRUE(heavy.try_post([&] { ++done; })) << "room again once they ran";
}

TEST(HeavyWork, StoppingDropsWhatWaits) {
  std::atomic<int> ran{0};
  std::promise<void> started, release;
  std::thread releaser;
  {
    HeavyWork heavy(1, 8);
    ASSERT_TRUE(heavy.try_post([&] {
      started.set_value();
      release.get_future().wait();
      ++ran;
    }));
    ASSERT_TRUE(heavy.try_post([&] { ++ran; }));
    started.get_future().wait();
    releaser = std::thread([&] {
      std::this_thread::sleep_for(50ms);
      release.set_value();
    });
  }  // drops the waiting job, joins once the running one is done
  releaser.join();
  EXPECT_EQ(ran, 1) << "the running job finished, the waiting one was dropped";
}

}  // namespace
}  // namespace psplab::net
