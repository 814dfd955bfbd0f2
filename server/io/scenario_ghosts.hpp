#pragma once
// The optional "ghosts" of a scenario file: comparison robots that run beside the main one in
// lockstep, differing only in their controller, as `POST /api/v1/ghosts` adds them live:
//   "ghosts": [{"controller": {"kind": "pid", "params": {"kp": 0.2}}}, …]   (at most kMaxScenarioGhosts)
// Each ghost starts as the main robot does at t = 0 (robot, trajectory, conditions) but with fresh
// controllers of its kind (no warm start); the timeline's non-controller actions (disturbances,
// payload, trajectory, …) reach it too, its controller actions do not.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/io/action_json.hpp"

namespace psplab {

/// Most ghosts a scenario may name (the live session's limit, live::kMaxGhosts).
inline constexpr std::size_t kMaxScenarioGhosts = 3;

/// Parses the "ghosts" array at `path`; throws InputError naming "ghosts[i].controller.kind", the
/// parameter or the count limit.
std::vector<ControllerChoice> parse_scenario_ghosts(const nlohmann::json& j, const std::string& path);

}  // namespace psplab
