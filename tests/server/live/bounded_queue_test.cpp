#include "server/live/bounded_queue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

namespace psplab::live {
namespace {

TEST(BoundedQueue, AFullQueueRefusesAndKeepsTheValue) {
  BoundedQueue<std::unique_ptr<int>> q(4);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(q.try_push(std::make_unique<int>(k)));
  auto extra = std::make_unique<int>(99);
  EXPECT_FALSE(q.try_push(extra));
  ASSERT_TRUE(extra);  // not moved from
  EXPECT_EQ(q.free_cells(), 0u);
  std::unique_ptr<int> out;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(*out, k);  // FIFO
  }
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(q.free_cells(), 4u);
}

TEST(BoundedQueue, ManyProducersLoseNothing) {
  BoundedQueue<int> q(1024);
  constexpr int kPerProducer = 5000;
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p)
    producers.emplace_back([&q, p] {
      for (int k = 0; k < kPerProducer;) {
        int v = p * kPerProducer + k;
        if (q.try_push(v))
          ++k;
        else
          std::this_thread::yield();
      }
    });
  std::vector<int> last(3, -1);
  int received = 0, disorder = 0, v = 0;
  while (received < 3 * kPerProducer) {
    if (!q.try_pop(v)) {
      std::this_thread::yield();
      continue;
    }
    const int p = v / kPerProducer;
    disorder += v % kPerProducer <= last[static_cast<std::size_t>(p)];
    last[static_cast<std::size_t>(p)] = v % kPerProducer;
    ++received;
  }
  for (auto& t : producers) t.join();
  EXPECT_EQ(disorder, 0);  // each producer's values arrive in its order
  EXPECT_FALSE(q.try_pop(v));
}

TEST(BoundedQueue, CapacityMustBeAPowerOfTwo) { EXPECT_THROW(BoundedQueue<int>(6), std::invalid_argument); }

}  // namespace
}  // namespace psplab::live
