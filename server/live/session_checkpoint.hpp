#pragma once
// A live session's full state at one step, as the store keeps it (server/store, psplab serve
// --data): the robots a Fork command copies (main and ghosts) with each simulation's checkpoint
// (server/io/checkpoint_json.hpp), the trajectory object, the scenario's name, paused and speed.
//   {"version": 1, "step", "time", "paused", "speed": number or "max",
//    "scenario": {"name", "title", "description"}, "trajectory": {…},
//    "robots": [{"slot": 0 (main) | 1…3 (ghosts), "robot": the ghost's id, "simulation": {…}}],
//    "next_ghost": the id the next ghost gets,
//    "timeline": the scenario's entries still to come, by time [{"time": s, "robot"?: ghost id, <action>: value…}]}
// A restored session continues from that step bit for bit with its ghosts' ids (a file without
// "robot" and "next_ghost" numbers them again from 1, in slot order); its scenario export starts at
// that step (as a fork's does) and its pending timeline applies at the same steps as it would have.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "server/live/live_session.hpp"
#include "server/live/scenario_start.hpp"

namespace psplab::live {

/// The format session_checkpoint() writes and the only one restore_session() reads.
inline constexpr int kSessionCheckpointVersion = 1;

/// The checkpoint of a session from `forked` (the robots a Fork command copied, main first) and
/// `state` (the session's state at that command). Throws CheckpointError (checkpoint_json.hpp) for
/// a robot JSON cannot hold.
nlohmann::json session_checkpoint(const ScenarioStart& forked, const SessionState& state);

/// What a restored session starts from.
struct RestoredStart {
  ScenarioStart start;  ///< the robots at the checkpoint's step, its trajectory object and scenario info
  bool paused = false;
  double speed = 1.0;     ///< factor, or kUnlimitedSpeed
  std::int64_t step = 0;  ///< the checkpoint's step
};

/// Reads session_checkpoint()'s JSON back onto `model` (the robot every session of the server runs).
/// Throws InputError naming the field path and the limit, or the engine's SimulationError naming the
/// part of a robot that does not fit.
RestoredStart restore_session(const nlohmann::json& j, const std::shared_ptr<const RobotModel>& model);

}  // namespace psplab::live
