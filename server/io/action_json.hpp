#pragma once
// Timeline actions: the one JSON vocabulary for changes to a running simulation. Scenario
// timeline entries ({"time": s, <action>: value}), REST bodies and WebSocket commands all parse
// their change through parse_action(), so they accept the same objects and refuse bad input with
// the same InputError (field path, value, allowed range).
//
// Actions (key: value):
//   trajectory: a trajectory object (trajectory_json.hpp), checked reachable up front
//   controller: "kind" | {"kind"?, "preset"?, "params"?: {name: value}, "joint"?: 0..2} (joint only without
//               kind; a preset sets every parameter of the kind, then "params" override some)
//   controller_param: {"name", "value", "joint"?: -1..2}
//   rules: [3 rule sets] (rules.json of a run: warm start of each joint)
//   disturbance: {"channel", "profile", "force" | "torque", "moment", "duration", "frequency"}
//   remove_disturbance: id (an integer ≥ 1: the n-th disturbance added since the start or reset)
//   clear_disturbances: true (or {})
//   payload: kg in [0, 20]
//   friction: {"viscous": N·m·s/rad, "coulomb": N·m}
//   fault: [f1, f2, f3] each in [0, 1]
//   noise: {"angle_std": rad, "rate_std": rad/s}
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/simulation.hpp"

namespace psplab {

/// One parsed action: the engine changes it stands for and the JSON it came from.
struct Action {
  std::string key;              ///< the action's name ("payload", "disturbance", …)
  nlohmann::json value;         ///< its value as given (what a timeline entry or an export writes back)
  std::string path;             ///< where `value` was in its input ("" when it is the whole REST body)
  std::vector<Change> changes;  ///< applied in order at one step (a controller kind + its params: several)
  bool perturbs = false;  ///< counts as a disturbance for recovery reporting (disturbance, payload, friction, fault)
};

/// What parse_action() needs to know about the simulation it targets.
struct ActionContext {
  const RobotModel* robot = nullptr;  ///< for reachability of trajectories (required for "trajectory")
  /// Controller kind the params are checked against when an action names no kind ("" = check at apply).
  std::string controller_kind;
  double start_time = 0;  ///< start of a disturbance [s] (scenario: the entry's time; live: 0 = now)
};

/// A trajectory object that the robot can follow throughout; an unreachable one is refused naming
/// the first time and tool point where it leaves the workspace, and which limit it crosses.
std::shared_ptr<const Trajectory> parse_reachable_trajectory(const nlohmann::json& j, const std::string& path,
                                                             const RobotModel& robot);

/// A controller choice {"kind", "preset"?, "params"?: {name: value}}: the kind and its parameters in order
/// (a preset's values first, every parameter of the kind, then the explicit ones).
struct ControllerChoice {
  std::string kind;
  std::vector<std::pair<std::string, double>> params;
};

/// Parses {"kind", "preset"?, "params"?} (scenario "controller", a ghost's controller), checking every
/// parameter against the kind's table; throws InputError naming "path.kind" or "path.params.<name>".
ControllerChoice parse_controller_choice(const nlohmann::json& j, const std::string& path);

/// Every action key, in the order of the file comment.
std::span<const std::string_view> action_keys();

/// True for actions that target one robot's controller (controller, controller_param, rules); in a
/// live session they reach the robot they name, every other action reaches all of them.
bool is_controller_action(const Action& action);

/// Parses the action `key` with `value`; `path` names the value in errors ("timeline[2].payload").
/// Throws InputError naming the field, the value and the allowed range; an unknown key lists action_keys().
Action parse_action(std::string_view key, const nlohmann::json& value, const std::string& path,
                    const ActionContext& context);

}  // namespace psplab
