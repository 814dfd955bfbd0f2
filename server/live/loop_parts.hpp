#pragma once
// The simulation thread's parts assembled for one scenario (LiveSession owns one; tests and
// benchmarks drive one directly on their own thread).
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/live/loop_core.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_book.hpp"

namespace psplab::live {

/// Everything the simulation thread works on, built together for a scenario: counters, outbox,
/// shared status, one ring per robot slot and the core; and the worker's book of what it sends.
/// LiveSession owns one; tests and benchmarks drive one directly on their own thread.
struct LoopParts {
  /// The parts for `start` (prepare_start()); capacities are powers of two (the ghosts' rings hold
  /// `ghost_sample_capacity` samples, 0: as the main robot's); exports are named `export_name`.
  LoopParts(ScenarioStart start, std::size_t sample_capacity, std::size_t outbox_capacity,
            std::string export_name = "live", std::size_t ghost_sample_capacity = 0);
  /// The parts for `scenario` (prepare_start() here); `trajectory` is its trajectory object.
  LoopParts(const Scenario& scenario, const nlohmann::json& trajectory, std::size_t sample_capacity,
            std::size_t outbox_capacity);
  /// Applies a command at once (no handler; the reply goes to the outbox).
  void apply(Command command);
  /// Takes everything out of the outbox, in order, each item through the book as the worker
  /// takes it.
  std::vector<OutItem> drain();

  LoopCounters counters;
  Outbox outbox;
  SharedStatus status;
  std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts> rings;
  std::unique_ptr<LoopCore> core;
  std::unique_ptr<SessionBook> book;  ///< the worker's side
};

}  // namespace psplab::live
