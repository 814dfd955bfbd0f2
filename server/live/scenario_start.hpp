#pragma once
// How a live session takes a scenario file: parsed and checked for the live loop
// (parse_live_scenario), then built into a ScenarioStart off the simulation thread — the main robot
// at t = 0 with its warm start learned or loaded, its ghosts, its timeline as commands — which the
// simulation thread only swaps in (LoopCore). The same path serves the scenario `psplab serve
// --scenario FILE` starts with and one posted to POST /api/v1/session/scenario, which is also held
// to what a running session can change.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "server/io/scenario.hpp"
#include "server/live/outbox.hpp"

namespace psplab::live {

/// Longest warm-start learning a posted scenario may ask for [s of simulated time]: it runs on the
/// thread that answers the request (about 5 ms per simulated second on a 2-core machine).
inline constexpr double kMaxPostedLearnFor = 60;

/// How parse_live_scenario() reads a scenario.
struct LiveScenarioRules {
  std::filesystem::path base_dir = ".";   ///< resolves warm_start.rules_file (start-up scenario only)
  std::optional<LoopTiming> loop_timing;  ///< overrides simulation.loop_timing (the server's --loop-timing)
  /// Set for a scenario posted to a running session, started with `running`: its robot and control
  /// period must be the same (the loop's clock, the clients' drawings), warm_start.rules_file is
  /// refused (a posted body must not read the server's files) and learn_for is at most
  /// kMaxPostedLearnFor.
  const Scenario* running = nullptr;
};

/// Parses `j` as `psplab run` does (duration optional: live sessions ignore it), then applies
/// `rules`. Throws InputError naming the field, the value and the limit.
Scenario parse_live_scenario(const nlohmann::json& j, const LiveScenarioRules& rules);

/// A scenario built for the live loop. LoopCore swaps its contents in and leaves what it replaced
/// here, so that the worker thread, not the simulation thread, frees it.
struct ScenarioStart {
  ScenarioInfo info;
  nlohmann::json trajectory;                                 ///< the trajectory object as given
  std::optional<Simulation> main;                            ///< at t = 0, warm start applied
  std::array<std::optional<Simulation>, kMaxGhosts> ghosts;  ///< the scenario's ghosts, in order
  /// The ghosts' ids as another session numbered them (a Fork's copy keeps them); 0: numbered afresh.
  std::array<RobotId, kMaxGhosts> ghost_ids{};
  RobotId next_ghost = 1;  ///< with ghost_ids: the id that session's next ghost would get
  std::vector<std::unique_ptr<PendingCommand>> timeline;  ///< entries as ApplyActions, by time (stable)
  std::vector<double> timeline_times;                     ///< their times [s]
};

/// The robots `start` holds: its main robot and its ghosts.
std::size_t robot_count(const ScenarioStart& start);

/// Builds the start of `scenario` (make_simulation without the timeline, which becomes commands so
/// that it is logged, broadcast and exported like any change); `trajectory` is its JSON object.
/// Throws InputError if a ghost cannot be built.
ScenarioStart prepare_start(const Scenario& scenario, nlohmann::json trajectory);

/// Puts `entries` (time [s], command; by time) in `start`'s timeline as scenario timeline entries.
void set_timeline(ScenarioStart& start, const std::vector<std::pair<double, Command>>& entries);

/// A ghost of `main`: an independent copy as it is now (state, trajectory, disturbances, conditions)
/// with fresh controllers of `kind` and `params` on all joints. Throws std::invalid_argument
/// (SimulationError, ParamError) for a kind or parameter the engine refuses.
Simulation make_ghost(const Simulation& main, const std::string& kind,
                      const std::vector<std::pair<std::string, double>>& params);

}  // namespace psplab::live
