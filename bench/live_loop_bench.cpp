// The live session's loop: one lockstep step of 1 or 4 robots (LoopCore::step, samples published),
// the cost of a command after many earlier ones (flat: the step keeps no history), and whole
// single-step commands through a running session (queue, simulation thread, worker).
#include <benchmark/benchmark.h>

#include "server/io/scenario.hpp"
#include "server/live/command_json.hpp"
#include "server/live/loop_parts.hpp"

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

/// One command on a session with three ghosts after range(0) earlier changes, by kind (range(1)):
/// 0 a slider (one gain), 1 a two-gain change (applied to copies first), 2 a push. Each iteration
/// applies the command and one step; the time per iteration should not depend on range(0).
void BM_LiveCommandAfterChanges(benchmark::State& state) {
  LoopParts loop(parse_scenario(circle(), "."), circle()["trajectory"], 1u << 16, 1u << 12);
  LoopCore& core = *loop.core;
  const RobotModel model;
  const ActionContext context{&model, "", 0};
  const auto command = [&](int kind, std::int64_t k) {
    const double gain = 30.0 + static_cast<double>(k % 20);
    if (kind == 0) return parse_command(json{{"op", "controller"}, {"params", {{"k1", gain}}}}, context);
    if (kind == 1) return parse_command(json{{"op", "controller"}, {"params", {{"k1", gain}, {"k2", gain}}}}, context);
    return parse_command(json::parse(R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse",
                                         "force": [0.5, 0, 0], "duration": 0.002})"),
                         context);
  };
  for (const char* ghost : {"pid", "smc", "sofnn"}) loop.apply(AddGhost{ghost, {}});
  // 25 s of simulated time first, whatever the number of earlier changes (spread over it). The
  // earlier changes set what is already set (so every case steps the same robot with as many learnt
  // rules) and are the three kinds in turn.
  const double k1 = core.main().controller(0).param("k1"), k2 = core.main().controller(0).param("k2");
  const Command earlier[] = {
      parse_command(json{{"op", "controller"}, {"params", {{"k1", k1}}}}, context),
      parse_command(json{{"op", "controller"}, {"params", {{"k1", k1}, {"k2", k2}}}}, context),
      parse_command(json{{"op", "apply"}, {"payload", core.main().conditions().payload_mass}}, context)};
  constexpr std::int64_t kWarmSteps = 25000;
  std::int64_t k = 0, c = 0;
  for (; k < kWarmSteps; ++k) {
    for (; c < state.range(0) * (k + 1) / kWarmSteps; ++c) loop.apply(earlier[c % 3]);
    core.step(k);
    if ((k & 255) == 0) loop.drain();
  }
  loop.drain();
  std::vector<Command> commands;  // parsed beforehand: the boundary's work is not the loop's
  for (int c = 0; c < 4096; ++c) commands.push_back(command(static_cast<int>(state.range(1)), c));
  // made by submit() on a client's thread: not the loop's work
  std::vector<std::unique_ptr<PendingCommand>> batch;
  std::size_t next = 0;
  const auto refill = [&] {
    loop.drain();
    batch.clear();
    for (int b = 0; b < 256; ++b) {
      batch.push_back(std::make_unique<PendingCommand>());
      batch.back()->command = commands[(next + static_cast<std::size_t>(b)) % commands.size()];
    }
  };
  refill();
  for (auto _ : state) {
    core.apply(std::move(batch[next++ & 255]));
    core.step(k++);
    if ((next & 255) == 0) {
      state.PauseTiming();
      refill();
      state.ResumeTiming();
    }
    if (core.faulted()) state.SkipWithError("faulted");
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rules"] = core.main().last_sample().rules[0];
}
BENCHMARK(BM_LiveCommandAfterChanges)
    ->ArgNames({"earlier", "kind"})
    ->ArgsProduct({{0, 10000, 100000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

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
