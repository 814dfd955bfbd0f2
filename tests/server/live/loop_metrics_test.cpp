#include "server/live/loop_metrics.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

TEST(LoopMetrics, ValuesLandInTheirBuckets) {
  LoopCounters c;
  c.record_jitter(500);         // ≤ 1 µs
  c.record_jitter(1'000);       // ≤ 1 µs (bounds are inclusive)
  c.record_jitter(60'000);      // ≤ 100 µs
  c.record_jitter(50'000'000);  // above every bound
  c.record_jitter(-20);         // early wake-ups count as 0
  c.record_compute(3'000);
  c.count_step();
  c.count_overrun();
  c.count_busy();
  c.set_realtime(true);
  const LoopMetrics m = c.snapshot();
  EXPECT_EQ(m.jitter.counts[0], 3u);
  EXPECT_EQ(m.jitter.counts[6], 1u);
  EXPECT_EQ(m.jitter.counts[kTimingBuckets - 1], 1u);
  EXPECT_EQ(m.jitter.count, 5u);
  EXPECT_DOUBLE_EQ(m.jitter.max_s, 0.05);
  EXPECT_NEAR(m.jitter.sum_s, 0.0500615, 1e-12);
  EXPECT_EQ(m.compute.counts[2], 1u);
  EXPECT_EQ(m.steps, 1u);
  EXPECT_EQ(m.overruns, 1u);
  EXPECT_EQ(m.refused_busy, 1u);
  EXPECT_TRUE(m.realtime_priority);
}

}  // namespace
}  // namespace psplab::live
