#include "server/live/command_json.hpp"

#include <array>
#include <cmath>

#include "server/io/json_input.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 18> kOps = {"apply",
                                                   "trajectory",
                                                   "controller",
                                                   "snapshot",
                                                   "disturbance",
                                                   "remove_disturbance",
                                                   "clear_disturbances",
                                                   "pause",
                                                   "resume",
                                                   "reset",
                                                   "step",
                                                   "speed",
                                                   "add_ghost",
                                                   "remove_ghost",
                                                   "get_controller",
                                                   "get_rules",
                                                   "export_snapshot",
                                                   "export_scenario"};

RobotId read_robot(const json& body, const std::string& path) {
  RobotId robot = kMainRobot;
  optional_field(body, "robot", path, [&](const json& v, const std::string& f) {
    robot = static_cast<RobotId>(read_integer(v, f, 0, 1'000'000'000));
  });
  return robot;
}

/// Live actions start at the step they are applied: start time 0 means "from now".
ActionContext live_context(const ActionContext& context) {
  ActionContext c = context;
  c.start_time = 0;
  return c;
}

ApplyActions one_action(std::string_view key, const json& value, const std::string& path, const ActionContext& context,
                        RobotId robot = kMainRobot) {
  ApplyActions a;
  a.robot = robot;
  a.actions.push_back(parse_action(key, value, path, live_context(context)));
  return a;
}

Command parse_apply(const json& body, const std::string& path, const ActionContext& context) {
  if (!body.is_object()) throw InputError(path, "must be an object {\"robot\"?: id, <action>: value, …}");
  ApplyActions a;
  a.robot = read_robot(body, path);
  for (const auto& [key, value] : body.items())
    if (key != "robot") a.actions.push_back(parse_action(key, value, join_path(path, key), live_context(context)));
  if (a.actions.empty()) throw InputError(path, "needs at least one action");
  return a;
}

Command parse_controller_op(const json& body, const std::string& path, const ActionContext& context) {
  require_keys(body, path, {"kind", "preset", "params", "joint", "robot"});
  json value = body;
  value.erase("robot");
  return one_action("controller", value, path, context, read_robot(body, path));
}

Command parse_snapshot(const json& body, const std::string& path, const ActionContext& context) {
  if (body.is_array()) return one_action("rules", body, path, context);
  require_keys(body, path, {"rules", "robot"});
  return one_action("rules", required_field(body, "rules", path), join_path(path, "rules"), context,
                    read_robot(body, path));
}

Command parse_speed(const json& body, const std::string& path) {
  require_keys(body, path, {"speed"});
  const json& v = required_field(body, "speed", path);
  const std::string f = join_path(path, "speed");
  if (v.is_string()) {
    if (v.get<std::string>() != "max") throw InputError(f, "must be a factor in [0.1, 10] or \"max\", got " + v.dump());
    return SetSpeed{kUnlimitedSpeed};
  }
  if (!v.is_number()) throw InputError(f, "must be a factor in [0.1, 10] or \"max\", got " + v.dump());
  return SetSpeed{read_number(v, f, kMinSpeed, kMaxSpeed)};
}

/// An op whose body carries at most a robot id.
template <class C>
Command robot_op(const json& body, const std::string& path) {
  require_keys(body, path, {"robot"});
  return C{read_robot(body, path)};
}

/// An op with an empty body.
template <class C>
Command empty_op(const json& body, const std::string& path) {
  require_keys(body, path, {});
  return C{};
}

}  // namespace

std::span<const std::string_view> command_ops() { return kOps; }

Command parse_command(std::string_view op, const json& body, const ActionContext& context, const std::string& path) {
  if (op == "apply") return parse_apply(body, path, context);
  if (op == "trajectory") return one_action("trajectory", body, path, context);
  if (op == "controller") return parse_controller_op(body, path, context);
  if (op == "snapshot") return parse_snapshot(body, path, context);
  if (op == "disturbance") return one_action("disturbance", body, path, context);
  if (op == "remove_disturbance") {
    require_keys(body, path, {"id"});
    return one_action("remove_disturbance", required_field(body, "id", path), join_path(path, "id"), context);
  }
  if (op == "clear_disturbances") {
    require_keys(body, path, {});
    return one_action("clear_disturbances", true, path, context);
  }
  if (op == "pause") return empty_op<Pause>(body, path);
  if (op == "resume") return empty_op<Resume>(body, path);
  if (op == "reset") return empty_op<Reset>(body, path);
  if (op == "step") {
    require_keys(body, path, {"steps"});
    StepN s;
    optional_field(body, "steps", path,
                   [&](const json& v, const std::string& f) { s.steps = read_integer(v, f, 1, kMaxStepsPerCommand); });
    return s;
  }
  if (op == "speed") return parse_speed(body, path);
  if (op == "add_ghost") {
    require_keys(body, path, {"controller"});
    ControllerChoice c =
        parse_controller_choice(required_field(body, "controller", path), join_path(path, "controller"));
    return AddGhost{std::move(c.kind), std::move(c.params)};
  }
  if (op == "remove_ghost") {
    require_keys(body, path, {"robot"});
    return RemoveGhost{static_cast<RobotId>(
        read_integer(required_field(body, "robot", path), join_path(path, "robot"), 1, 1'000'000'000))};
  }
  if (op == "get_controller") return robot_op<GetController>(body, path);
  if (op == "get_rules") return robot_op<GetRules>(body, path);
  if (op == "export_snapshot") return robot_op<ExportSnapshot>(body, path);
  if (op == "export_scenario") return empty_op<ExportScenario>(body, path);
  std::string ops;
  for (std::string_view o : kOps) ops += (ops.empty() ? "" : ", ") + std::string(o);
  throw InputError(join_path(path, "op"), "unknown command \"" + std::string(op) + "\" (one of: " + ops + ")");
}

Command parse_command(const json& message, const ActionContext& context) {
  if (!message.is_object())
    throw InputError("", "a command must be an object {\"op\": name, …}, got " + message.dump());
  const std::string op = read_string(required_field(message, "op", ""), "op");
  json body = message;
  body.erase("op");
  return parse_command(op, body, context, "");
}

int http_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid: return 400;
    case ErrorCode::not_found: return 404;
    case ErrorCode::conflict: return 409;
    case ErrorCode::busy: return 429;
    case ErrorCode::stopped: return 503;
    case ErrorCode::internal: return 500;
  }
  return 500;
}

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid: return "invalid_field";
    case ErrorCode::not_found: return "not_found";
    case ErrorCode::conflict: return "conflict";
    case ErrorCode::busy: return "busy";
    case ErrorCode::stopped: return "stopped";
    case ErrorCode::internal: return "internal_error";
  }
  return "unknown";
}

json to_json(const CommandError& error) {
  return {{"code", to_string(error.code)}, {"message", error.message}, {"field", error.field}};
}

}  // namespace psplab::live
