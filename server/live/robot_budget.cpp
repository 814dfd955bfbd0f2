#include "server/live/robot_budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "server/live/loop_clock.hpp"

namespace psplab::live {

double measure_step_cost(const Simulation& sim, int rounds, int steps) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<Simulation> copy;
  for (int r = 0; r < rounds; ++r) {
    copy.emplace(sim);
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

}  // namespace psplab::live
