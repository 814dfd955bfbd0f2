#pragma once
// Timing of the simulation thread: period jitter (actual wake-up − deadline), compute time per
// loop iteration and overruns, counted by the simulation thread with relaxed atomics (no locks,
// no allocation) and read by anyone as a plain snapshot (for /metrics).
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>

namespace psplab::live {

/// Upper bounds of the histogram buckets [ns]; a last bucket holds everything above.
inline constexpr std::array<std::int64_t, 13> kTimingBucketsNs = {1'000,     2'000,     5'000,     10'000,  20'000,
                                                                  50'000,    100'000,   200'000,   500'000, 1'000'000,
                                                                  2'000'000, 5'000'000, 10'000'000};
inline constexpr std::size_t kTimingBuckets = kTimingBucketsNs.size() + 1;

/// A fixed-bucket histogram snapshot (counts per bucket, not cumulative).
struct TimingHistogram {
  std::array<std::uint64_t, kTimingBuckets>
      counts{};             ///< counts[i]: values ≤ kTimingBucketsNs[i] (and > the bound before); last: above all
  std::uint64_t count = 0;  ///< sum of counts
  double sum_s = 0;         ///< sum of the values [s]
  double max_s = 0;         ///< largest value [s]
};

/// Resolution and range of the fine jitter histogram behind the quantiles: 1 µs buckets up to 10 ms
/// (later wake-ups count in the last bucket; the maximum is kept exactly).
inline constexpr std::int64_t kFineBucketNs = 1'000;
inline constexpr std::size_t kFineBuckets = 10'000;

/// Period-jitter quantiles since the start [s], from the fine histogram: each is the upper bound of
/// the 1 µs bucket the quantile falls in (0 before any real-time step).
struct JitterQuantiles {
  double p50_s = 0, p99_s = 0, p999_s = 0;
};

/// What LiveSession::metrics() returns.
struct LoopMetrics {
  TimingHistogram jitter;            ///< wake-up − deadline of real-time steps [s] (never negative)
  JitterQuantiles jitter_quantiles;  ///< of the same wake-ups, at 1 µs resolution
  TimingHistogram compute;           ///< wall time of one loop iteration: commands, every robot's step, publication [s]
  std::uint64_t steps = 0;           ///< loop iterations that stepped the robots (all runs, all modes)
  std::uint64_t overruns = 0;        ///< real-time steps that finished after the next deadline
  std::uint64_t commands = 0;        ///< commands applied or answered by the simulation thread
  std::uint64_t refused_busy = 0;    ///< submits refused because the command queue was full
  std::uint64_t events_lost = 0;     ///< events the simulation thread could not queue (0 unless the worker stalls)
  bool realtime_priority = false;    ///< SCHED_FIFO was granted to the simulation thread
  double spin_s = 0;                 ///< time the simulation thread polled the clock before deadlines [s]
  double cpu_s = 0;                  ///< the simulation thread's CPU time [s] (updated every 1000 iterations)
};

/// The simulation thread's counters (single writer, any readers).
class LoopCounters {
 public:
  void record_jitter(std::int64_t ns) {
    add(jitter_, ns);
    const auto bucket = std::min<std::size_t>(static_cast<std::size_t>(std::max<std::int64_t>(ns, 0) / kFineBucketNs),
                                              kFineBuckets - 1);
    fine_jitter_[bucket].fetch_add(1, std::memory_order_relaxed);
  }
  void add_spin(std::int64_t ns) { spin_ns_.fetch_add(ns, std::memory_order_relaxed); }
  void set_cpu(std::int64_t ns) { cpu_ns_.store(ns, std::memory_order_relaxed); }
  void record_compute(std::int64_t ns) { add(compute_, ns); }
  void count_step() { steps_.fetch_add(1, std::memory_order_relaxed); }
  void count_overrun() { overruns_.fetch_add(1, std::memory_order_relaxed); }
  void count_command() { commands_.fetch_add(1, std::memory_order_relaxed); }
  void count_busy() { refused_busy_.fetch_add(1, std::memory_order_relaxed); }
  void count_event_lost() { events_lost_.fetch_add(1, std::memory_order_relaxed); }
  void set_realtime(bool granted) { realtime_.store(granted, std::memory_order_relaxed); }

  LoopMetrics snapshot() const;

 private:
  struct Histogram {
    std::array<std::atomic<std::uint64_t>, kTimingBuckets> counts{};
    std::atomic<std::int64_t> sum_ns{0};
    std::atomic<std::int64_t> max_ns{0};
  };
  static void add(Histogram& h, std::int64_t ns);
  static TimingHistogram read(const Histogram& h);

  Histogram jitter_, compute_;
  std::array<std::atomic<std::uint64_t>, kFineBuckets> fine_jitter_{};
  std::atomic<std::int64_t> spin_ns_{0}, cpu_ns_{0};
  std::atomic<std::uint64_t> steps_{0}, overruns_{0}, commands_{0}, refused_busy_{0}, events_lost_{0};
  std::atomic<bool> realtime_{false};
};

}  // namespace psplab::live
