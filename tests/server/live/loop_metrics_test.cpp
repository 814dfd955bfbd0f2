#include "server/live/loop_metrics.hpp"

#include <gtest/gtest.h>

namespace psplab::live {
namespace {

TEST(LoopMetrics, JitterQuantilesHaveMicrosecondResolution) {
  LoopCounters c;
  EXPECT_EQ(c.snapshot().jitter_quantiles.p99_s, 0.0) << "nothing recorded yet";
  for (int k = 0; k < 989; ++k) c.record_jitter(4'200);  // in [4, 5) µs
  for (int k = 0; k < 10; ++k) c.record_jitter(73'500);  // in [73, 74) µs
  c.record_jitter(20'000'000);                           // beyond the fine range: counted, the max kept
  c.add_spin(2'000);
  c.set_cpu(9'000);
  const LoopMetrics m = c.snapshot();
  EXPECT_NEAR(m.jitter_quantiles.p50_s, 5e-6, 1e-12);
  EXPECT_NEAR(m.jitter_quantiles.p99_s, 74e-6, 1e-12);
  EXPECT_NEAR(m.jitter_quantiles.p999_s, 74e-6, 1e-12);
  EXPECT_DOUBLE_EQ(m.jitter.max_s, 0.02);
  EXPECT_NEAR(m.spin_s, 2e-6, 1e-12);
  EXPECT_NEAR(m.cpu_s, 9e-6, 1e-12);
  c.record_jitter(20'000'000);  // now the 99.9th percentile is past the fine range: the max
  EXPECT_DOUBLE_EQ(c.snapshot().jitter_quantiles.p999_s, 0.02);
}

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
