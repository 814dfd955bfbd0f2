// The live session's loop: one lockstep step of 1 or 4 robots (LoopCore::step, samples published),
// and whole single-step commands through a running session (queue, simulation thread, worker).
#include <benchmark/benchmark.h>

#include "server/live/loop_parts.hpp"
#include "server/io/scenario.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

json circle() {
  return json::parse(R"({"duration": 10, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                         "simulation": {"loop_timing": "measured"}})");
}

void BM_LiveLoopStep(benchmark::State& state) {
  LoopParts loop(parse_scenario(circle(), "."), circle()["trajectory"], 1u << 16, 1u << 12);
  LoopCore& core = *loop.core;
  const char* ghosts[] = {"pid", "smc", "sofnn"};
  for (int g = 0; g < state.range(0) - 1; ++g) loop.apply(AddGhost{ghosts[g], {}});
  std::int64_t k = 0;
  for (int w = 0; w < 2000; ++w) core.step(k++);  // past the start-up
  for (auto _ : state) {
    core.step(k++);
    if ((k & 1023) == 0) loop.drain();
    if (core.faulted()) state.SkipWithError("faulted");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LiveLoopStep)->Arg(1)->Arg(4);

void BM_LiveSessionSteps(benchmark::State& state) {
  LiveConfig c;
  c.scenario = circle();
  c.speed = kUnlimitedSpeed;
  c.start_paused = true;
  c.realtime_priority = false;
  LiveSession session(c);
  session.start();
  constexpr std::int64_t kSteps = 10000;
  for (auto _ : state) {
    const Reply r = session.call(StepN{kSteps});
    if (!r.ok) state.SkipWithError(r.error.message.c_str());
    if (session.state().faulted) {
      state.PauseTiming();
      session.call(Reset{});
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
}
BENCHMARK(BM_LiveSessionSteps)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace psplab::live
