#pragma once
// The simulation thread's parts assembled for one scenario (LiveSession owns one; tests and
// benchmarks drive one directly on their own thread).
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "server/live/loop_core.hpp"
#include "server/live/scenario_start.hpp"

namespace psplab::live {

/// Everything the simulation thread works on, built together for a scenario: counters, outbox,
/// shared status, one ring per robot slot and the core. LiveSession owns one; tests and benchmarks
/// drive one directly on their own thread.
struct LoopParts {
  /// The parts for `start` (prepare_start()); capacities are powers of two.
  LoopParts(ScenarioStart start, std::size_t sample_capacity, std::size_t outbox_capacity);
  /// The parts for `scenario` (prepare_start() here); `trajectory` is its trajectory object.
  LoopParts(const Scenario& scenario, const nlohmann::json& trajectory, std::size_t sample_capacity,
            std::size_t outbox_capacity);
  /// Applies a command at once (no handler; the reply goes to the outbox).
  void apply(Command command);
  /// Takes everything out of the outbox (what the worker would receive), in order.
  std::vector<OutItem> drain();

  LoopCounters counters;
  Outbox outbox;
  SharedStatus status;
  std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts> rings;
  std::unique_ptr<LoopCore> core;
};

}  // namespace psplab::live
