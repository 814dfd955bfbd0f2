#include "server/live/loop_metrics.hpp"

#include <algorithm>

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
  return m;
}

}  // namespace psplab::live
