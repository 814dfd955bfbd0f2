#pragma once
// JSON → Command: the one parser for REST bodies and WebSocket commands. Timeline actions inside
// go through parse_action() (server/io/action_json.hpp), the same function scenario files use, so a
// field is refused with the same InputError (field path, value, allowed range) everywhere.
//
// Ops and their bodies (every body is a JSON object unless said otherwise; unknown keys refused):
//   apply               {"robot"?: id, <action>: value, …}  one or more timeline actions at one step
//   trajectory          a trajectory object                 (PUT /trajectory)
//   controller          {"kind"?, "params"?: {name: value}, "joint"?: 0..2, "robot"?: id}  (PATCH /controller)
//   snapshot            [3 rule sets] or {"rules": [3 rule sets], "robot"?: id}  (PUT /controller/snapshot)
//   disturbance         a disturbance object                (POST /disturbances); reply {"disturbance_ids": [id]}
//   remove_disturbance  {"id": n}                           (DELETE /disturbances/{id})
//   clear_disturbances  {}
//   pause | resume | reset   {}
//   step                {"steps"?: 1..100000}  (default 1; POST /sim/step)
//   speed               {"speed": 0.1..10 | "max"}           (PATCH /sim)
//   add_ghost           {"controller": {"kind", "params"?}} (POST /ghosts)
//   remove_ghost        {"robot": id}                       (DELETE /ghosts/{id})
//   get_controller | get_rules | export_snapshot   {"robot"?: id}
//   export_scenario     {}
// A WebSocket message {"op": name, …body fields} goes through parse_command(message).
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "server/live/command.hpp"

namespace psplab::live {

/// Every op parse_command() accepts, in the order of the file comment.
std::span<const std::string_view> command_ops();

/// Parses one command; throws InputError (server/io/json_input.hpp) naming the field under `path`
/// (e.g. "body.params.k1"; "" for the top level), the value and the allowed range.
/// `context` gives the robot model for trajectory reachability (start_time is ignored: live
/// disturbances start at the step they are applied).
Command parse_command(std::string_view op, const nlohmann::json& body, const ActionContext& context,
                      const std::string& path = "");

/// Parses {"op": name, …}: the op and the other members as its body.
Command parse_command(const nlohmann::json& message, const ActionContext& context);

/// The HTTP status an error code stands for: 400, 404, 409, 429 (busy), 503 (stopped).
int http_status(ErrorCode code);
/// "invalid_field", "not_found", "conflict", "busy", "stopped".
std::string_view to_string(ErrorCode code);
/// {"code", "message", "field"} (the API wraps it as {"error": …}).
nlohmann::json to_json(const CommandError& error);

}  // namespace psplab::live
