#include "server/live/loop_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace psplab::live {

void LoopCounters::add(Histogram& h, std::int64_t ns) {
  ns = std::max<std::int64_t>(ns, 0);
  const auto bucket = static_cast<std::size_t>(std::lower_bound(kTimingBucketsNs.begin(), kTimingBucketsNs.end(), ns) -
                                               kTimingBucketsNs.begin());
  h.counts[bucket].fetch_add(1, std::memory_order_relaxed);
  h.sum_ns.fetch_add(ns, std::memory_order_relaxed);
  if (ns > h.max_ns.load(std::memory_order_relaxed)) h.max_ns.store(ns, std::memory_order_relaxed);  // one writer
}

TimingHistogram LoopCounters::read(const Histogram& h) {
  TimingHistogram t;
  for (std::size_t i = 0; i < kTimingBuckets; ++i) {
    t.counts[i] = h.counts[i].load(std::memory_order_relaxed);
    t.count += t.counts[i];
  }
  t.sum_s = 1e-9 * static_cast<double>(h.sum_ns.load(std::memory_order_relaxed));
  t.max_s = 1e-9 * static_cast<double>(h.max_ns.load(std::memory_order_relaxed));
  return t;
}

LoopMetrics LoopCounters::snapshot() const {
  LoopMetrics m;
  m.jitter = read(jitter_);
  m.compute = read(compute_);
  m.steps = steps_.load(std::memory_order_relaxed);
  m.overruns = overruns_.load(std::memory_order_relaxed);
  m.commands = commands_.load(std::memory_order_relaxed);
  m.refused_busy = refused_busy_.load(std::memory_order_relaxed);
  m.events_lost = events_lost_.load(std::memory_order_relaxed);
  m.realtime_priority = realtime_.load(std::memory_order_relaxed);
  m.spin_s = 1e-9 * static_cast<double>(spin_ns_.load(std::memory_order_relaxed));
  m.cpu_s = 1e-9 * static_cast<double>(cpu_ns_.load(std::memory_order_relaxed));
  std::array<std::uint64_t, kFineBuckets> counts;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < kFineBuckets; ++i) total += counts[i] = fine_jitter_[i].load(std::memory_order_relaxed);
  const auto quantile = [&](double q) {  // upper bound of the bucket holding the q-quantile
    if (total == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kFineBuckets; ++i)
      if ((seen += counts[i]) >= rank)
        return i + 1 == kFineBuckets ? m.jitter.max_s : 1e-9 * static_cast<double>((i + 1) * kFineBucketNs);
    return m.jitter.max_s;
  };
  m.jitter_quantiles = {quantile(0.5), quantile(0.99), quantile(0.999)};
  return m;
}

}  // namespace psplab::live
