#pragma once
// The typed command vocabulary of a live session: every write and read a client (REST or
// WebSocket) can ask of the simulation thread. Commands are parsed at the boundary
// (command_json.hpp), queued to the real-time thread, applied at a step boundary and answered
// with a Reply on the session's worker thread.
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "server/io/action_json.hpp"

namespace psplab::live {

/// A robot of the session: 0 is the main robot, ghosts get 1, 2, 3, … (never reused).
using RobotId = int;
inline constexpr RobotId kMainRobot = 0;
/// Most ghosts beside the main robot.
inline constexpr int kMaxGhosts = 3;
/// Speed factor meaning "as fast as possible" (no sleeping between steps).
inline constexpr double kUnlimitedSpeed = std::numeric_limits<double>::infinity();
inline constexpr double kMinSpeed = 0.1;   ///< slowest real-time factor
inline constexpr double kMaxSpeed = 10.0;  ///< fastest real-time factor (besides unlimited)
/// Most steps one StepN may ask for.
inline constexpr std::int64_t kMaxStepsPerCommand = 100000;

/// Applies timeline actions (a trajectory, a controller, a disturbance, payload, friction, fault,
/// noise, rules, removal of a disturbance…) at the next step boundary, all at that one step.
/// Controller actions (controller, controller_param, rules) go to `robot` only; every other action
/// goes to every robot (main and ghosts), so that they stay in lockstep. If any change is refused
/// on any robot, none is applied (checked before applying).
struct ApplyActions {
  std::vector<Action> actions;
  RobotId robot = kMainRobot;
};
struct Pause {};   ///< stop stepping (commands are still applied)
struct Resume {};  ///< step again in real time from now (new deadlines)
struct StepN {
  std::int64_t steps = 1;
};  ///< only while paused: run `steps` steps at once; reply: the state after
/// Every robot back to the start (Simulation::reset); ghosts kept. `automatic`: the session's own
/// reset after a fault of the main robot (LiveConfig::auto_reset), refused (conflict) unless the
/// main robot is still faulted, so that it never resets a session someone else already reset.
struct Reset {
  bool automatic = false;
};
struct SetSpeed {
  double factor = 1.0;
};  ///< in [kMinSpeed, kMaxSpeed] or kUnlimitedSpeed
/// A ghost: a copy of the main robot as it is now (state, trajectory, disturbances, conditions)
/// with fresh controllers of `kind` and `params` on all joints. At most kMaxGhosts at a time.
struct AddGhost {
  std::string kind;
  std::vector<std::pair<std::string, double>> params;
};
struct RemoveGhost {
  RobotId robot = 0;
};
struct GetController {
  RobotId robot = kMainRobot;
};  ///< reply: {"kind", "params": [per joint {name: value}]}
struct GetRules {
  RobotId robot = kMainRobot;
};  ///< reply: the rules of each joint with firing (rules_json + firing)
struct ExportSnapshot {
  RobotId robot = kMainRobot;
};  ///< reply: rules.json of each joint (loadable by a "rules" action)
/// Reply: the session since the start or the last reset as a scenario (session_export.hpp).
struct ExportScenario {};
struct ScenarioStart;  // scenario_start.hpp
/// Resets the session into another scenario, built beforehand off the simulation thread
/// (LiveSession::prepare_scenario): its main robot and ghosts replace every robot, its timeline
/// plays from t = 0. Pause and speed are kept. Reply: {"scenario": {"name", "title", "description"},
/// "robots": [{"robot", "controller"}], "trajectory"}.
struct LoadScenario {
  std::shared_ptr<ScenarioStart> start;
};
/// Copies every robot as it is now (state, controllers with their rules, trajectory, disturbances,
/// conditions) and the scenario timeline's entries still to come into `into`, which the caller made
/// beforehand; the worker adds the trajectory object
/// and the scenario info. The start of a new session forked from this one (LiveSession's second
/// constructor). Reply body: null.
struct Fork {
  std::shared_ptr<ScenarioStart> into;
};
/// Copies every robot into an anchor of the session's past (session_past.hpp), as every command that
/// changes a robot does; the worker asks for one every kAnchorSteps steps. Reply body: null.
struct TakeAnchor {};

using Command = std::variant<ApplyActions, Pause, Resume, StepN, Reset, SetSpeed, AddGhost, RemoveGhost, GetController,
                             GetRules, ExportSnapshot, ExportScenario, LoadScenario, Fork, TakeAnchor>;

/// Why a command was refused; the API maps these to HTTP statuses.
enum class ErrorCode {
  invalid,    ///< bad input (400): `field` names it, the message states the value and the allowed range
  not_found,  ///< no such robot or disturbance (404)
  conflict,   ///< not allowed in the current state, e.g. StepN while running, a fourth ghost (409)
  busy,       ///< the command queue is full; try again (429 / 503)
  stopped,    ///< the session is not running (503)
  internal,   ///< the server failed unforeseen (500); the session is faulted, the log says why
};

/// A refusal: code, offending field ("" if none) and a message naming the limit.
struct CommandError {
  ErrorCode code = ErrorCode::invalid;
  std::string field;
  std::string message;
};

/// The answer to one command.
struct Reply {
  bool ok = true;
  CommandError error;  ///< meaningful when !ok
  /// The step boundary at which the command took effect: the index of the first step that runs
  /// with it (for StepN: the session's step count after the steps), and its simulated time [s].
  std::int64_t step = 0;
  double time = 0;
  /// Sequence number of the event this command produced (change applied, paused, …), 0 if none.
  std::uint64_t event_seq = 0;
  /// Command-specific result: ApplyActions {"disturbance_ids": [...]} (ids given to added
  /// disturbances); StepN the state (live_json state_json); AddGhost {"robot": id}; the Get*/Export*
  /// commands their document. Null otherwise (a null json allocates nothing).
  nlohmann::json body;
};

/// The command's name in logs ("apply", "pause", "step", …, "load_scenario"), by alternative.
std::string_view command_name(const Command& command);

/// A refused Reply.
Reply refusal(ErrorCode code, std::string field, std::string message);

}  // namespace psplab::live
