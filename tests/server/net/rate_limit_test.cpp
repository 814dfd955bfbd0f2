#include "server/net/rate_limit.hpp"

#include <gtest/gtest.h>

namespace psplab::net {
namespace {

using namespace std::chrono_literals;

TEST(RateLimit, BucketRefillsAtItsRate) {
  const auto t0 = std::chrono::steady_clock::time_point{} + 1h;
  TokenBucket b{2, t0};
  EXPECT_TRUE(b.take(10, 2, t0));
  EXPECT_TRUE(b.take(10, 2, t0));
  EXPECT_FALSE(b.take(10, 2, t0));
  EXPECT_FALSE(b.take(10, 2, t0 + 50ms));  // half a token
  EXPECT_TRUE(b.take(10, 2, t0 + 150ms));  // 1.5 tokens by now
  EXPECT_TRUE(b.take(10, 2, t0 + 10s));    // capped at the burst
  EXPECT_TRUE(b.take(10, 2, t0 + 10s));
  EXPECT_FALSE(b.take(10, 2, t0 + 10s));
}

TEST(RateLimit, KeysHaveTheirOwnBuckets) {
  RateLimiter limiter(1, 3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(limiter.allow("a"));
  EXPECT_FALSE(limiter.allow("a"));
  EXPECT_TRUE(limiter.allow("b"));
}

TEST(RateLimit, ZeroRateDisables) {
  RateLimiter limiter(0, 0);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(limiter.allow("a"));
}

}  // namespace
}  // namespace psplab::net
