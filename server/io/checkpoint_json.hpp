#pragma once
// A simulation's checkpoint (SimulationCheckpoint, engine/simulation.hpp) ↔ JSON: a live session's
// full state, to store and to restore or branch from later. One object with "version": 1; every
// other key is the name of the SimulationCheckpoint member it holds, nested structs alike ("state":
// {"position", "velocity", "time"}), except where a format of this folder already says it:
//   robot: robot_json's object; config: a scenario's "simulation" object (scenario.hpp);
//   requested_trajectory, trajectory: trajectory_json's object, or {"transition": {"from", "from_time",
//     "to", "duration"}} for a blend in progress (trajectories inside it alike);
//   controllers[j]: {"kind", "params": {name: value}, "learned", "initial" (rules_json's rule sets
//     with firing), "last_clip", "events": [{"kind", "rule"}]};
//   conditions: the timeline actions that set them (action_json): {"payload", "friction", "fault", "noise"};
//   disturbances: disturbance_json's object plus "start", "id" and "started";
//   timeline: [{"time": s, <action>: value}] in action_json's vocabulary, but a trajectory change is
//     {"time", "trajectory", "transition"} and a disturbance {"time", "disturbance": as above} (the
//     vocabulary ties a blend to the ramp-in and a start to the entry's time);
//   noise: {"counter": the splitmix64 state word as hex digits (JSON readers may round integers
//     above 2^53), "spare", "has_spare"}; fault: null or a name; fault_limit: a name.
// Doubles are written in their shortest round-trip form, so what is read back is bit-identical, and
// a checkpoint of the restored simulation is the same JSON.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/field_error.hpp"
#include "engine/simulation.hpp"

namespace psplab {

/// The format checkpoint_to_json writes and the only one checkpoint_from_json reads.
inline constexpr int kCheckpointVersion = 1;

/// A checkpoint that JSON cannot hold; field() is the path of the culprit, e.g.
/// "controllers[0].learned.rules[3].weight" for a NaN that a non-finite fault left in a rule.
class CheckpointError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// The checkpoint as JSON. Throws CheckpointError for a number that is not finite (JSON has no NaN
/// or infinity; a running simulation holds none, an endless disturbance leaves its duration out) and
/// for a trajectory the formats cannot describe (a kind of its own, a ramp-in around a blend).
nlohmann::json checkpoint_to_json(const SimulationCheckpoint& checkpoint);

/// Reads a checkpoint back; `path` names `j` in errors ("" at the root of a document). Every field
/// checkpoint_to_json writes is required and no other is allowed; each is checked at this boundary:
/// its type, its range, the trajectories, disturbances, changes and controller states as their own
/// readers and the engine check them. Throws InputError naming the field path and the limit. Whether
/// the parts fit together (time and step count, disturbance ids, reachability on the model) is what
/// the restoring Simulation constructor checks, naming the same paths.
SimulationCheckpoint checkpoint_from_json(const nlohmann::json& j, const std::string& path = "");

}  // namespace psplab
