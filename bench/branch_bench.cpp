// What branching costs (docs/protocol.md, "Branching"): an anchor (TakeAnchor: every robot copied on
// the simulation thread, every 1 000 steps of a running session) and the replay of a branch from the
// anchor to 1 000 steps later (the most a branch replays), with 1 and 4 robots. Compare the replay
// with 1 000 × BM_LiveLoopStep of the same run.
//   psplab_bench --benchmark_filter='Branch|Anchor|LiveLoopStep'
#include <benchmark/benchmark.h>

#include "server/io/scenario.hpp"
#include "server/live/branch_replay.hpp"
#include "server/live/loop_parts.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

json measured_circle() {
  return json::parse(R"({"duration": 10, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                         "simulation": {"loop_timing": "measured"}})");
}

/// A session of `robots` robots with an anchor at step 2 000 and the 1 000 steps after it in its past.
struct Recorded {
  explicit Recorded(std::int64_t robots)
      : loop(parse_scenario(measured_circle(), "."), measured_circle()["trajectory"], 1u << 12, 1u << 12) {
    const char* ghosts[] = {"pid", "smc", "sofnn"};
    for (std::int64_t g = 0; g < robots - 1; ++g) apply(AddGhost{ghosts[g], {}});
    steps(2000);
    apply(TakeAnchor{});
    steps(kAnchorSteps);
  }
  void feed() {
    for (OutItem& item : loop.drain())
      if (item.command) past.take(*item.command, *loop.book->view());
    past.follow(loop.rings);
  }
  void apply(Command c) {
    loop.apply(std::move(c));
    feed();
  }
  void steps(std::int64_t n) {
    for (std::int64_t k = 1; k <= n; ++k) {
      loop.core->step(0);
      if (k % 1000 == 0) feed();
    }
    feed();
  }
  LoopParts loop;
  SessionPast past{1e-3};
};

void BM_BranchReplay(benchmark::State& state) {
  Recorded run(state.range(0));
  const std::int64_t at = run.past.range().last_step;
  for (auto _ : state) {
    ScenarioStart start;
    replay_branch(run.past.plan(at), start);
    benchmark::DoNotOptimize(start.main->steps());
  }
  state.counters["steps"] = static_cast<double>(kAnchorSteps);
}
BENCHMARK(BM_BranchReplay)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_TakeAnchor(benchmark::State& state) {
  Recorded run(state.range(0));
  for (auto _ : state) {
    run.loop.apply(TakeAnchor{});
    benchmark::DoNotOptimize(run.loop.drain());
  }
}
BENCHMARK(BM_TakeAnchor)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace psplab::live
