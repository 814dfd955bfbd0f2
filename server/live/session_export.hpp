#pragma once
// Session export: a live session since its start or last reset as a scenario file (the format
// `psplab run` reads), so that a browser session becomes a headless regression test. The file holds
// the start configuration (robot, simulation, trajectory, controller kind) and a timeline: at
// t = 0 each joint's controller parameters and warm-start rules, then every change that reached
// the main robot as an entry at the step it was applied (time = step · control_period, written
// with full double precision). With modelled loop timing, `psplab run` on it reproduces the main
// robot's samples bit for bit (all fields but compute_time).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "server/live/command.hpp"
#include "server/live/live_session.hpp"

namespace psplab::live {

/// The start of the export of a main robot with model `robot`, settings `simulation`, `controller`
/// and warm-start sets `warm_start` on `trajectory` (as right after construction or reset):
/// {"robot", "simulation", "trajectory", "controller": {"kind"}, "timeline": [t = 0 entries]}.
nlohmann::json export_baseline(const RobotParams& robot, const SimulationConfig& simulation,
                               const nlohmann::json& trajectory, const ControllerView& controller,
                               const std::array<RuleSet, 3>& warm_start);

/// The worker's record of a session for export.
class SessionRecord {
 public:
  /// Starts over from `baseline` (export_baseline()).
  void restart(nlohmann::json baseline);
  /// Records the actions of a command applied at `step` that reached the main robot (every
  /// non-controller action; controller actions only when `robot` is the main robot).
  void add(std::int64_t step, double control_period, const std::vector<Action>& actions, RobotId robot);
  /// The scenario after `steps` steps (duration = steps · control_period, at least 1 ms).
  nlohmann::json scenario(std::int64_t steps, double control_period, const std::string& name) const;

 private:
  nlohmann::json baseline_ = nlohmann::json::object();
  nlohmann::json entries_ = nlohmann::json::array();  ///< timeline entries after the baseline's own
};

}  // namespace psplab::live
