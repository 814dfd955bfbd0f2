// The simulation thread's steady state allocates nothing, and a command's allocations do not grow
// with the session: a counting global operator new (this test has its own binary,
// live_alloc_tests, so the replacement affects nothing else) around LoopCore::step() for every
// robot kind, with samples published and the outbox drained, and around commands: one change (a
// slider, the conditions, a push) and pause, resume, speed allocate nothing on that thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "server/io/scenario.hpp"
#include "server/live/command_json.hpp"
#include "server/live/loop_parts.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace psplab::live {
namespace {

using nlohmann::json;

/// Counts allocations while `body` runs.
template <class F>
long allocations_during(F body) {
  g_allocations = 0;
  g_counting = true;
  body();
  g_counting = false;
  return g_allocations.load();
}

class LoopCoreAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(LoopCoreAllocation, SteadyStateStepsAllocateNothing) {
  const json j = json::parse(R"({"duration": 10, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                                 "simulation": {"loop_timing": "measured"}})");
  LoopParts loop(parse_scenario(j, "."), j["trajectory"], 1u << 10, 1u << 12);
  LoopCore& core = *loop.core;
  // main robot of the parameter's kind, plus one ghost of each other kind
  Action kind;
  kind.key = "controller";
  kind.value = GetParam();
  kind.changes.push_back(SetController{GetParam()});
  loop.apply(ApplyActions{{kind}, kMainRobot});
  for (const char* ghost : {"pid", "smc", "sofnn"}) loop.apply(AddGhost{ghost, {}});
  auto drain = [&] { loop.drain(); };
  for (int k = 0; k < 1000; ++k) core.step(k);  // the start-up: rules grow, events flow
  drain();
  const long allocations = allocations_during([&] {
    for (int k = 0; k < 1000; ++k) core.step(k);
  });
  drain();
  EXPECT_FALSE(core.faulted());
  EXPECT_EQ(core.steps(), 2000);
  EXPECT_EQ(allocations, 0) << "allocations in 1000 steady-state steps of 4 robots";
  std::vector<StampedSample> out;
  EXPECT_EQ(loop.rings[0]->copy_since(1990, out, 100).copied, 10u);
}

INSTANTIATE_TEST_SUITE_P(MainKinds, LoopCoreAllocation, ::testing::Values("dgfnc", "pid", "sofnn"));

TEST(LoopCoreAllocation, GainsConditionsPushesAndTimingAllocateNothingEvenAfterTenThousandChanges) {
  const json j = json::parse(R"({"duration": 10, "trajectory": {"kind": "circle"}, "controller": {"kind": "dgfnc"},
                                 "simulation": {"loop_timing": "modelled"}})");
  LoopParts loop(parse_scenario(j, "."), j["trajectory"], 1u << 10, 1u << 12);
  LoopCore& core = *loop.core;
  for (const char* ghost : {"pid", "smc", "sofnn"}) loop.apply(AddGhost{ghost, {}});
  const RobotModel model;
  const auto parse = [&](const char* text) { return parse_command(json::parse(text), {&model, "", 0}); };
  const Command commands[] = {
      parse(R"({"op": "controller", "params": {"k1": 40}})"),           // a slider
      parse(R"({"op": "controller", "params": {"k1": 40, "k2": 3}})"),  // two gains
      parse(R"({"op": "apply", "payload": 0.5, "friction": {"viscous": 0, "coulomb": 0}})"),
      parse(R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse", "force": [0.1, 0, 0],
                "duration": 0.001})"),
      parse(R"({"op": "pause"})"),
      parse(R"({"op": "resume"})"),
      parse(R"({"op": "speed", "speed": 1})"),
      parse(R"({"op": "controller", "kind": "dgfnc", "params": {"k1": 40}})")};  // a kind, then a gain: copies
  std::int64_t k = 0;
  const auto cost = [&] {  // allocations of each command, applied at once then stepped past
    std::vector<long> per_command;
    for (const Command& c : commands) {
      auto pending = std::make_unique<PendingCommand>();  // made by submit(), off the loop's thread
      pending->command = c;
      per_command.push_back(allocations_during([&] { core.apply(std::move(pending)); }));
      core.step(k++);
      core.step(k++);
      loop.drain();
    }
    return per_command;
  };
  const auto changes = [&](int n) {
    for (int c = 0; c < n; ++c) {
      loop.apply(commands[c % 4]);
      if (c % 2 == 0) core.step(k++);
      if (c % 256 == 0) loop.drain();
    }
    loop.drain();
  };
  changes(1000);  // past the bound of the ended disturbances a view lists
  const std::vector<long> early = cost();
  changes(9000);
  const std::vector<long> late = cost();
  const std::size_t copies = early.size() - 1;
  for (std::size_t i = 0; i < copies; ++i) {
    EXPECT_EQ(early[i], 0) << "command " << i << " (slider, two gains, conditions, push, pause, resume, speed)";
    EXPECT_EQ(late[i], 0) << "command " << i << " after 10 000 changes";
  }
  EXPECT_GT(early[copies], 0) << "a kind change works on copies";
  EXPECT_LE(late[copies], early[copies] + early[copies] / 10 + 8) << "whose cost does not grow with the session";
  EXPECT_FALSE(core.faulted());
}

TEST(LoopCoreAllocation, TheCounterSeesAllocations) {
  volatile std::size_t n = 100;
  std::vector<int> v;
  EXPECT_EQ(allocations_during([&] { v.resize(n); }), 1);
}

}  // namespace
}  // namespace psplab::live
