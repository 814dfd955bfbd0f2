#pragma once
// What the simulation thread reports of its robots after a command, in fixed storage inside the
// command (PendingCommand): filling one copies numbers and views of static tables, and never
// allocates. The worker turns it into the SessionView and the reply bodies (session_book.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "engine/simulation.hpp"
#include "server/live/command.hpp"
#include "server/live/live_session.hpp"

namespace psplab::live {

/// Most parameters of one controller kind (DGFNC has 20); a test holds every kind to it.
inline constexpr std::size_t kMaxControllerParams = 32;

/// One robot slot as the simulation thread saw it.
struct RobotSnapshot {
  bool present = false;  ///< false: a free ghost slot (nothing else is set)
  RobotId robot = kMainRobot;
  std::string_view kind;  ///< its controller's kind (static storage)
  /// Per joint: the kind's parameter specs (static tables) and their values, in the specs' order.
  std::array<std::span<const ParamSpec>, 3> specs;
  std::array<std::array<double, kMaxControllerParams>, 3> values{};
  Fault fault = Fault::none;  ///< why it stopped (none while it runs)
  Reach limit = Reach::ok;    ///< which workspace limit, if that was why
  std::int64_t steps = 0;     ///< its step count
  double time = 0;            ///< its simulated time [s]
};

/// Every robot slot (main first, then the ghost slots) and the main robot's conditions.
struct LoopSnapshot {
  std::array<RobotSnapshot, 1 + kMaxGhosts> robots;
  PlantConditions conditions;   ///< payload, friction, fault factors, noise now
  SimulationConfig simulation;  ///< the main robot's simulation settings
  RobotParams robot;            ///< the main robot's model parameters
};

/// Fills `out` with robot `id` as `sim` is now (allocates nothing; throws std::length_error for a
/// kind with more than kMaxControllerParams parameters).
void take_snapshot(const Simulation& sim, RobotId id, RobotSnapshot& out);

/// The rule base and integral of each joint of `sim` (export_rules(), with the firing of the last
/// update); copies the rules.
std::array<RuleSet, 3> rule_sets(const Simulation& sim);

/// The controller of `robot` as views and replies show it.
ControllerView controller_view(const RobotSnapshot& robot);

}  // namespace psplab::live
