// Wake-up latency of a bare thread at 1 kHz (cyclictest's measurement, with the simulation
// thread's own wake_at): how late an absolute-deadline wake-up is, by spin window, with SCHED_FIFO
// when allowed, timer slack 1 ns and the thread pinned to the last CPU. What the loop can at best
// reach on this machine; docs/load.md puts it beside the loop's own jitter.
//   psplab_bench --benchmark_filter=WakeUp
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <vector>

#include "server/live/loop_clock.hpp"

namespace psplab::live {
namespace {

void BM_WakeUpLatency(benchmark::State& state) {
  const std::int64_t spin_ns = 1000 * state.range(0);
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.size() >= 2) pin_thread({cpus.back()});
  tighten_timer_slack();
  sched_param fifo{};
  fifo.sched_priority = std::max(1, sched_get_priority_max(SCHED_FIFO) / 2);
  const bool realtime = pthread_setschedparam(pthread_self(), SCHED_FIFO, &fifo) == 0;
  constexpr std::int64_t kPeriodNs = 1'000'000;
  std::vector<std::int64_t> late;
  late.reserve(static_cast<std::size_t>(state.max_iterations));
  std::int64_t spun = 0;
  const std::int64_t cpu_before = thread_cpu_ns();
  std::int64_t deadline = now_ns() + kPeriodNs;
  for (auto _ : state) {
    spun += wake_at(deadline, spin_ns);
    late.push_back(now_ns() - deadline);
    deadline += kPeriodNs;
  }
  const std::int64_t cpu = thread_cpu_ns() - cpu_before;
  const sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  std::sort(late.begin(), late.end());
  const auto at = [&](double q) {
    return 1e-3 * static_cast<double>(late[std::min(late.size() - 1, static_cast<std::size_t>(q * late.size()))]);
  };
  state.counters["p50_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["p999_us"] = at(0.999);
  state.counters["max_us"] = 1e-3 * static_cast<double>(late.back());
  state.counters["over_100us"] =
      static_cast<double>(std::count_if(late.begin(), late.end(), [](std::int64_t ns) { return ns > 100'000; }));
  state.counters["cpu_pct"] = 100.0 * static_cast<double>(cpu) / static_cast<double>(late.size() * kPeriodNs);
  state.counters["spin_pct"] = 100.0 * static_cast<double>(spun) / static_cast<double>(late.size() * kPeriodNs);
  state.counters["fifo"] = realtime ? 1 : 0;
}
BENCHMARK(BM_WakeUpLatency)
    ->ArgName("spin_us")
    ->Arg(0)
    ->Arg(20)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Iterations(5000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace psplab::live
