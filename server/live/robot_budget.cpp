#include "server/live/robot_budget.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "server/live/loop_clock.hpp"

namespace psplab::live {

double measure_step_cost(const Simulation& sim, int rounds, int steps, int warmup) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<Simulation> copy;
  for (int r = 0; r < rounds; ++r) {
    copy.emplace(sim);
    int warmed = 0;
    while (warmed < warmup && copy->step(0)) ++warmed;
    const std::int64_t begin = thread_cpu_ns();  // CPU time: a busy machine preempts, it does not slow the step
    int stepped = 0;
    while (stepped < steps && copy->step(0)) ++stepped;
    const std::int64_t elapsed = thread_cpu_ns() - begin;
    if (stepped > 0) best = std::min(best, interval_seconds(elapsed) / stepped);
  }
  return best;
}

std::size_t robots_within(double period_s, double step_cost_s) {
  if (!(step_cost_s > 0) || !std::isfinite(step_cost_s)) return 1;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(kRobotPeriodShare * period_s / step_cost_s)));
}

std::uint64_t usable_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  std::uint64_t memory =
      pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  std::ifstream limit("/sys/fs/cgroup/memory.max");  // "max" when unlimited
  std::string text;
  if (limit >> text && !text.empty() && text.find_first_not_of("0123456789") == std::string::npos) {
    const std::uint64_t cgroup = std::stoull(text);
    if (memory == 0 || cgroup < memory) memory = cgroup;
  }
  return memory;
}

std::size_t sessions_within(unsigned cores, std::uint64_t memory_bytes, std::size_t max_robots) {
  const std::size_t by_cores = kSessionsPerCore * std::max(1u, cores);
  const auto by_memory =
      static_cast<std::size_t>(kSessionMemoryShare * static_cast<double>(memory_bytes) / kSessionMemoryBytes);
  const std::size_t by_robots = max_robots > 1 ? max_robots - 1 : 1;
  return std::max<std::size_t>(1, std::min({by_cores, by_memory, by_robots}));
}

}  // namespace psplab::live
