// Per-call cost of one joint controller update. DGFNC and SOFNN at R = 1, 5, 10, 25 rules
// (loaded, growth switched off so R stays fixed), PID and SMC for reference.
// Run: ./build/release/bench/psplab_bench --benchmark_filter='Dgfnc|Sofnn|Pid|Smc'
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>

#include "engine/controller.hpp"

namespace psplab {
namespace {

constexpr std::size_t kInputCount = 1024;  // power of two: cycled with a mask

/// Varied inputs with errors of a few mrad and rad/s, so that every rule fires and nothing folds.
const std::array<JointSignals, kInputCount>& inputs() {
  static const auto table = [] {
    std::array<JointSignals, kInputCount> result{};
    for (std::size_t i = 0; i < kInputCount; ++i) {
      const double t = 1e-3 * static_cast<double>(i);
      result[i] = {.angle_ref = 0.02 * std::sin(3.1 * t),
                   .rate_ref = 0.062 * std::cos(3.1 * t),
                   .angle = 0.02 * std::sin(3.1 * t) + 0.004 * std::sin(17.0 * t),
                   .rate = 0.062 * std::cos(3.1 * t) + 0.5 * std::cos(23.0 * t),
                   .period = 1e-3};
    }
    return result;
  }();
  return table;
}

/// `count` rules on a grid around z = 0, width σ_c = 2.
RuleSet rule_grid(int count) {
  RuleSet set;
  for (int k = 0; k < count; ++k) {
    set.rules.push_back(
        {.centre = {0.004 * (k % 5 - 2), 0.8 * (k / 5 - 2)}, .width = {2, 2}, .weight = 1e-3 * (k % 3 - 1)});
  }
  return set;
}

void run_updates(benchmark::State& state, JointController& controller) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.update(inputs()[i++ & (kInputCount - 1)]));
  }
  state.counters["R"] = static_cast<double>(controller.rules().size());
}

void BM_DgfncUpdate(benchmark::State& state) {
  const auto controller = make_controller("dgfnc");
  controller->set_param("c_th", 1e9);  // C_add never exceeds it here: R stays as loaded
  controller->load_rules(rule_grid(static_cast<int>(state.range(0))));
  run_updates(state, *controller);
}
BENCHMARK(BM_DgfncUpdate)->Arg(1)->Arg(5)->Arg(10)->Arg(25);

void BM_SofnnUpdate(benchmark::State& state) {
  const auto controller = make_controller("sofnn");
  controller->set_param("gamma_th", 0);     // no growth
  controller->set_param("gamma_prune", 0);  // no decay: R stays as loaded
  controller->load_rules(rule_grid(static_cast<int>(state.range(0))));
  run_updates(state, *controller);
}
BENCHMARK(BM_SofnnUpdate)->Arg(1)->Arg(5)->Arg(10)->Arg(25);

void BM_PidUpdate(benchmark::State& state) {
  const auto controller = make_controller("pid");
  run_updates(state, *controller);
}
BENCHMARK(BM_PidUpdate);

void BM_SmcUpdate(benchmark::State& state) {
  const auto controller = make_controller("smc");
  run_updates(state, *controller);
}
BENCHMARK(BM_SmcUpdate);

}  // namespace
}  // namespace psplab
