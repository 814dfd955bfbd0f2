// Whole closed loop: 3 DGFNC controllers + reference IK + RK4 dynamics (4 substeps), one
// control period per iteration. items_per_second = control periods per second; dividing by
// 1000 (periods per simulated second at 1 kHz) gives simulated seconds per wall second.
// Run: ./build/release/bench/psplab_bench --benchmark_filter=ClosedLoop
#include <benchmark/benchmark.h>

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

}  // namespace
}  // namespace psplab
