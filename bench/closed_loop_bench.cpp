// Whole closed loop: 3 DGFNC controllers + reference IK + RK4 dynamics (a period in one step or 4 substeps), one
// control period per iteration. items_per_second = control periods per second; dividing by
// 1000 (periods per simulated second at 1 kHz) gives simulated seconds per wall second.
// Run: ./build/release/bench/psplab_bench --benchmark_filter=ClosedLoop
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "engine/simulation.hpp"

namespace psplab {
namespace {

void BM_ClosedLoopCircleDgfnc(benchmark::State& state) {
  auto model = std::make_shared<const RobotModel>();
  auto circle = std::make_shared<const Circle>();
  Simulation sim(model, {}, circle, "dgfnc");
  for (int k = 0; k < 3000; ++k) sim.step();  // past the learning transient: R is at its final size
  for (auto _ : state) {
    if (!sim.step()) state.SkipWithError("simulation faulted");
    benchmark::DoNotOptimize(sim.last_sample());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopCircleDgfnc);

/// One reference update along the circle at 1 kHz: the trajectory sample, tool IK from the last
/// solution (its first Newton step with the kept Jacobian), ḋ_ref and d̈_ref.
void BM_ReferenceUpdateCircle(benchmark::State& state) {
  const RobotModel model;
  const Circle circle;
  ReferenceGenerator generator(model);
  std::int64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(generator.update(circle.sample(1e-3 * static_cast<double>(k++))));
}
BENCHMARK(BM_ReferenceUpdateCircle);

/// One DGFNC update with the rule set the circle run really learns (joint 3: R = 25, centres
/// spread along ė by the start-up transient), fed steady-tracking inputs: the case the loop
/// spends its time in, where most rules are silent.
void BM_DgfncUpdateLearnedRules(benchmark::State& state) {
  auto model = std::make_shared<const RobotModel>();
  Simulation sim(model, {}, std::make_shared<const Circle>(), "dgfnc");
  for (int k = 0; k < 3000; ++k) sim.step();
  auto controller = sim.controller(2).clone();
  controller->set_param("c_th", 1e9);  // keep R fixed
  JointSignals in{.angle_ref = 0, .rate_ref = 0, .angle = 0, .rate = 0, .period = 1e-3};
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    in.angle = 1e-3 * std::sin(31.0 * t);
    in.rate = 0.03 * std::cos(31.0 * t);
    benchmark::DoNotOptimize(controller->update(in));
  }
  state.counters["R"] = static_cast<double>(controller->rules().size());
}
BENCHMARK(BM_DgfncUpdateLearnedRules);

}  // namespace
}  // namespace psplab
