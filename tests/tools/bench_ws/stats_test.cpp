#include "tools/bench_ws/stats.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <cmath>

namespace psplab {
namespace {

TEST(BenchStats, PercentileIsNearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100, unsorted
  EXPECT_EQ(*percentile(v, 0.50), 50);
  EXPECT_EQ(*percentile(v, 0.99), 99);
  EXPECT_EQ(*percentile(v, 1.0), 100);
  EXPECT_EQ(*percentile(v, 0.0), 1);
  EXPECT_EQ(*percentile({7}, 0.99), 7);
  EXPECT_EQ(*percentile({1, 2, 3}, 0.5), 2);  // ceil(1.5) = 2nd
  EXPECT_FALSE(percentile({}, 0.5));
}

TEST(BenchStats, SummarizeGivesMeanPercentilesAndMax) {
  const Distribution d = summarize({4, 1, 3, 2});
  EXPECT_EQ(d.count, 4u);
  EXPECT_DOUBLE_EQ(d.mean, 2.5);
  EXPECT_EQ(d.p50, 2);
  EXPECT_EQ(d.p99, 4);
  EXPECT_EQ(d.max, 4);
  EXPECT_EQ(summarize({}).count, 0u);
}

TEST(BenchStats, ProcStatSkipsACommandNameWithSpacesAndParentheses) {
  // Fields 14 and 15 (utime, stime) are 250 and 50 ticks.
  const char* line = "4242 (my (odd) server) S 1 4242 4242 0 -1 4194560 1000 0 0 0 250 50 0 0 20 0 3 0 100 0 0";
  const auto cpu = parse_proc_stat(line, 100.0);
  ASSERT_TRUE(cpu);
  EXPECT_DOUBLE_EQ(cpu->user, 2.5);
  EXPECT_DOUBLE_EQ(cpu->system, 0.5);
  EXPECT_DOUBLE_EQ(cpu->total(), 3.0);
  EXPECT_FALSE(parse_proc_stat("4242 (short) S 1 2", 100.0));
  EXPECT_FALSE(parse_proc_stat("no parenthesis", 100.0));
}

TEST(BenchStats, ProcStatusGivesTheResidentSetInBytes) {
  EXPECT_EQ(parse_proc_status_rss("Name:\tpsplab\nVmPeak:\t  9000 kB\nVmRSS:\t    2048 kB\nThreads: 4\n"),
            2048.0 * 1024);
  EXPECT_FALSE(parse_proc_status_rss("Name:\tpsplab\n"));
  EXPECT_FALSE(parse_proc_status_rss("VmRSS:\t 12 MB\n"));
  const auto own = read_process_rss(static_cast<int>(getpid()));
  ASSERT_TRUE(own);
  EXPECT_GT(*own, 1 << 20);
}

TEST(BenchStats, ReadsThisProcessCpu) {
  volatile double x = 0;
  for (int i = 0; i < 20'000'000; ++i) x = x + std::sqrt(static_cast<double>(i));  // burn a little CPU
  const auto cpu = read_process_cpu(static_cast<int>(getpid()));
  ASSERT_TRUE(cpu);
  EXPECT_GT(cpu->total(), 0.0);
  EXPECT_FALSE(read_process_cpu(-1));
}

constexpr const char* kBefore = R"(# HELP psplab_overruns_total Control periods that overran.
# TYPE psplab_overruns_total counter
psplab_overruns_total 2
psplab_period_jitter_seconds_bucket{le="1e-05"} 10
psplab_period_jitter_seconds_bucket{le="0.0001"} 10
psplab_period_jitter_seconds_bucket{le="0.001"} 10
psplab_period_jitter_seconds_bucket{le="+Inf"} 10
psplab_requests_total{status="200",path="/a b"} 5
)";
constexpr const char* kAfter = R"(psplab_overruns_total 3
psplab_period_jitter_seconds_bucket{le="1e-05"} 60
psplab_period_jitter_seconds_bucket{le="0.0001"} 108
psplab_period_jitter_seconds_bucket{le="0.001"} 110
psplab_period_jitter_seconds_bucket{le="+Inf"} 110
psplab_requests_total{status="200",path="/a b"} 9.5
garbage line without value
)";

TEST(BenchStats, PrometheusCountersAreReadAcrossTwoScrapes) {
  const MetricSamples before = parse_prometheus(kBefore), after = parse_prometheus(kAfter);
  EXPECT_EQ(before.size(), 6u);
  EXPECT_EQ(*counter_delta(before, after, "psplab_overruns_total"), 1);
  EXPECT_EQ(*counter_delta(before, after, "psplab_requests_total{status=\"200\",path=\"/a b\"}"), 4.5);
  EXPECT_FALSE(counter_delta(before, after, "missing"));
}

TEST(BenchStats, HistogramQuantileOfTheObservationsBetweenScrapes) {
  const MetricSamples before = parse_prometheus(kBefore), after = parse_prometheus(kAfter);
  // 100 new observations: 50 in [0, 1e-5], 48 in (1e-5, 1e-4], 2 in (1e-4, 1e-3].
  const auto p50 = histogram_quantile_delta(before, after, "psplab_period_jitter_seconds", 0.50);
  const auto p99 = histogram_quantile_delta(before, after, "psplab_period_jitter_seconds", 0.99);
  ASSERT_TRUE(p50 && p99);
  EXPECT_DOUBLE_EQ(*p50, 1e-5);                          // exactly at the first bucket's top
  EXPECT_NEAR(*p99, 1e-4 + (1e-3 - 1e-4) * 0.5, 1e-12);  // halfway into the third bucket
  EXPECT_FALSE(histogram_quantile_delta(before, before, "psplab_period_jitter_seconds", 0.99));  // nothing new
  EXPECT_FALSE(histogram_quantile_delta(before, after, "absent", 0.99));
  const MetricSamples tail = parse_prometheus("h_bucket{le=\"1\"} 1\nh_bucket{le=\"+Inf\"} 10\n");
  EXPECT_TRUE(std::isinf(*histogram_quantile_delta({}, tail, "h", 0.99)));
}

TEST(BenchStats, DeliveryRatiosPerClient) {
  const Delivery d = delivery({600, 595, 500}, 600.0);
  EXPECT_DOUBLE_EQ(d.min_ratio, 500.0 / 600.0);
  EXPECT_NEAR(d.mean_ratio, (1.0 + 595.0 / 600.0 + 500.0 / 600.0) / 3.0, 1e-12);
  EXPECT_EQ(d.total_frames, 1695u);
  EXPECT_EQ(d.clients_below_99, 1u);
  EXPECT_EQ(delivery({}, 600.0).total_frames, 0u);
}

}  // namespace
}  // namespace psplab
