#include "server/io/action_json.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "server/io/disturbance_json.hpp"
#include "server/io/json_input.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/trajectory_json.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 11> kActionKeys = {
    "trajectory",         "controller", "controller_param", "rules", "disturbance", "remove_disturbance",
    "clear_disturbances", "payload",    "friction",         "fault", "noise"};

/// A controller kind make_controller() knows; InputError under `path` otherwise.
std::unique_ptr<JointController> probe_controller(const std::string& kind, const std::string& path) {
  try {
    return make_controller(kind);
  } catch (const ParamError& e) {
    throw InputError(path, e.reason());
  }
}

/// Validates one parameter against `probe`'s table (ParamError → InputError under `path`).
void check_param(JointController& probe, const std::string& name, double value, const std::string& path) {
  try {
    probe.set_param(name, value);
  } catch (const ParamError& e) {
    throw InputError(path, e.reason());
  }
}

/// {name: value}, each checked against `probe` when there is one.
std::vector<std::pair<std::string, double>> parse_params(const json& j, const std::string& path,
                                                         JointController* probe) {
  if (!j.is_object()) throw InputError(path, "must be an object {name: value}, got " + j.dump());
  std::vector<std::pair<std::string, double>> params;
  for (const auto& [name, v] : j.items()) {
    const std::string f = join_path(path, name);
    const double value = read_number(v, f);
    if (probe) check_param(*probe, name, value, f);
    params.emplace_back(name, value);
  }
  return params;
}

/// Every parameter of `kind` under the preset named by `v` (a string).
std::vector<std::pair<std::string, double>> read_preset(const json& v, const std::string& path,
                                                        const std::string& kind) {
  const std::string name = read_string(v, path);
  try {
    return preset_values(kind, name);
  } catch (const ParamError& e) {
    throw InputError(path, e.reason());
  }
}

std::unique_ptr<JointController> probe_for(const ActionContext& c) {
  return c.controller_kind.empty() ? nullptr : make_controller(c.controller_kind);
}

void parse_controller(const json& v, const std::string& f, const ActionContext& context, Action& a) {
  if (v.is_string()) {
    const std::string kind = read_string(v, f);
    probe_controller(kind, f);
    a.changes.push_back(SetController{kind});
    return;
  }
  require_keys(v, f, {"kind", "preset", "params", "joint"});
  int joint = -1;
  optional_field(v, "joint", f,
                 [&](const json& x, const std::string& p) { joint = static_cast<int>(read_integer(x, p, 0, 2)); });
  std::unique_ptr<JointController> probe;
  if (const auto kind = v.find("kind"); kind != v.end()) {
    if (joint >= 0) throw InputError(join_path(f, "joint"), "a controller kind applies to all joints: leave out joint");
    const std::string k = read_string(*kind, join_path(f, "kind"));
    probe = probe_controller(k, join_path(f, "kind"));
    a.changes.push_back(SetController{k});
  } else if (!v.contains("params") && !v.contains("preset")) {
    throw InputError(f, "needs \"kind\", \"preset\" or \"params\"");
  } else {
    probe = probe_for(context);
  }
  if (const auto preset = v.find("preset"); preset != v.end()) {
    const std::string name = read_string(*preset, join_path(f, "preset"));
    if (probe) read_preset(*preset, join_path(f, "preset"), std::string(probe->kind()));  // else checked at apply
    a.changes.push_back(SetControllerPreset{name, joint});
  }
  if (const auto params = v.find("params"); params != v.end())
    for (auto& [name, value] : parse_params(*params, join_path(f, "params"), probe.get()))
      a.changes.push_back(SetControllerParam{name, value, joint});
}

void parse_controller_param(const json& v, const std::string& f, const ActionContext& context, Action& a) {
  require_keys(v, f, {"name", "value", "joint"});
  SetControllerParam c{read_string(required_field(v, "name", f), f + ".name"),
                       read_number(required_field(v, "value", f), f + ".value"), -1};
  optional_field(v, "joint", f,
                 [&](const json& x, const std::string& p) { c.joint = static_cast<int>(read_integer(x, p, -1, 2)); });
  if (auto probe = probe_for(context)) check_param(*probe, c.name, c.value, f);
  a.changes.push_back(c);
}

}  // namespace

std::shared_ptr<const Trajectory> parse_reachable_trajectory(const json& j, const std::string& path,
                                                             const RobotModel& robot) {
  auto trajectory = parse_trajectory(j, path);
  if (const auto bad = find_unreachable(robot, *trajectory)) {
    std::ostringstream os;
    os << "leaves the workspace first at t = " << bad->time << " s, tool point [" << bad->point.x() << ", "
       << bad->point.y() << ", " << bad->point.z() << "] m (" << to_string(bad->reason) << ")";
    throw InputError(path, os.str());
  }
  return trajectory;
}

ControllerChoice parse_controller_choice(const json& j, const std::string& path) {
  require_keys(j, path, {"kind", "preset", "params"});
  ControllerChoice c;
  c.kind = read_string(required_field(j, "kind", path), join_path(path, "kind"));
  auto probe = probe_controller(c.kind, join_path(path, "kind"));
  if (const auto preset = j.find("preset"); preset != j.end())
    c.params = read_preset(*preset, join_path(path, "preset"), c.kind);
  if (const auto params = j.find("params"); params != j.end()) {
    for (auto& param : parse_params(*params, join_path(path, "params"), probe.get()))
      c.params.push_back(std::move(param));
  }
  return c;
}

std::span<const std::string_view> action_keys() { return kActionKeys; }

Action parse_action(std::string_view key, const json& v, const std::string& f, const ActionContext& context) {
  Action a;
  a.key = std::string(key);
  a.value = v;
  a.path = f;
  if (key == "trajectory") {
    if (context.robot == nullptr) throw InputError(f, "no robot to check the trajectory against");
    // the trajectory's own ramp_in is also the blend time from the current reference (SetTrajectory::transition)
    a.changes.push_back(SetTrajectory{parse_reachable_trajectory(v, f, *context.robot), parse_ramp_in(v, f)});
  } else if (key == "controller") {
    parse_controller(v, f, context, a);
  } else if (key == "controller_param") {
    parse_controller_param(v, f, context, a);
  } else if (key == "rules") {
    a.changes.push_back(LoadRules{parse_rule_sets(v, f)});
  } else if (key == "disturbance") {
    a.changes.push_back(AddDisturbance{parse_disturbance(v, f, context.start_time)});
    a.perturbs = true;
  } else if (key == "remove_disturbance") {
    const double id = read_number(v, f, 1, 9.007199254740992e15);
    if (std::trunc(id) != id) throw InputError(f, "must be a whole number ≥ 1 (a disturbance id), got " + v.dump());
    a.changes.push_back(RemoveDisturbance{static_cast<std::uint64_t>(id)});
  } else if (key == "clear_disturbances") {
    if (!(v == json(true) || v == json::object())) throw InputError(f, "must be true, got " + v.dump());
    a.changes.push_back(ClearDisturbances{});
  } else if (key == "payload") {
    a.changes.push_back(SetPayload{read_number(v, f, 0.0, 20.0)});
    a.perturbs = true;
  } else if (key == "friction") {
    require_keys(v, f, {"viscous", "coulomb"});
    a.changes.push_back(SetFriction{read_number(required_field(v, "viscous", f), f + ".viscous", 0, 1),
                                    read_number(required_field(v, "coulomb", f), f + ".coulomb", 0, 1)});
    a.perturbs = true;
  } else if (key == "fault") {
    const Vec3 factor = read_vec3(v, f);
    for (int i = 0; i < 3; ++i)
      if (factor[i] < 0 || factor[i] > 1)
        throw InputError(f + "[" + std::to_string(i) + "]",
                         "each factor must be in [0, 1], got " + json(factor[i]).dump());
    a.changes.push_back(SetFault{factor});
    a.perturbs = true;
  } else if (key == "noise") {
    require_keys(v, f, {"angle_std", "rate_std"});
    SensorNoise n;
    optional_field(v, "angle_std", f,
                   [&](const json& x, const std::string& p) { n.angle_std = read_number(x, p, 0, 10); });
    optional_field(v, "rate_std", f,
                   [&](const json& x, const std::string& p) { n.rate_std = read_number(x, p, 0, 1000); });
    a.changes.push_back(SetSensorNoise{n});
  } else {
    std::string keys;
    for (std::string_view k : kActionKeys) keys += (keys.empty() ? "" : ", ") + std::string(k);
    throw InputError(f, "unknown action (one of: " + keys + ")");
  }
  return a;
}

bool is_controller_action(const Action& action) {
  return action.key == "controller" || action.key == "controller_param" || action.key == "rules";
}

}  // namespace psplab
