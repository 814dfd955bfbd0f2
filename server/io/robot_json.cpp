#include "server/io/robot_json.hpp"

#include <array>
#include <utility>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using Scalar = double RobotParams::*;
constexpr std::array<std::pair<const char*, Scalar>, 21> kScalars{{
    {"base_radius", &RobotParams::base_radius},
    {"leg_angle_offset", &RobotParams::leg_angle_offset},
    {"stroke_min", &RobotParams::stroke_min},
    {"stroke_max", &RobotParams::stroke_max},
    {"home", &RobotParams::home},
    {"arm_length", &RobotParams::arm_length},
    {"slide_min", &RobotParams::slide_min},
    {"tool_offset", &RobotParams::tool_offset},
    {"tilt_max", &RobotParams::tilt_max},
    {"screw_lead", &RobotParams::screw_lead},
    {"rotor_inertia", &RobotParams::rotor_inertia},
    {"viscous_friction", &RobotParams::viscous_friction},
    {"coulomb_friction", &RobotParams::coulomb_friction},
    {"coulomb_smoothing", &RobotParams::coulomb_smoothing},
    {"torque_max", &RobotParams::torque_max},
    {"platform_mass", &RobotParams::platform_mass},
    {"payload_mass", &RobotParams::payload_mass},
    {"carriage_mass", &RobotParams::carriage_mass},
    {"gravity", &RobotParams::gravity},
    {"stop_stiffness", &RobotParams::stop_stiffness},
    {"stop_damping", &RobotParams::stop_damping},
}};
constexpr const char* kInertia = "platform_inertia";

}  // namespace

RobotParams apply_robot_overrides(RobotParams base, const nlohmann::json& overrides, const std::string& path) {
  if (!overrides.is_object()) throw InputError(path, "must be an object of robot parameters");
  for (const auto& [key, value] : overrides.items()) {
    const std::string field = join_path(path, key);
    if (key == kInertia) {
      base.platform_inertia = read_vec3(value, field);
      continue;
    }
    bool known = false;
    for (const auto& [name, member] : kScalars) {
      if (key != name) continue;
      base.*member = read_number(value, field);
      known = true;
    }
    if (!known) throw InputError(field, "unknown robot parameter");
  }
  return base;
}

RobotModel robot_from_json(const nlohmann::json& overrides, const std::string& path) {
  const RobotParams params = apply_robot_overrides(RobotParams{}, overrides, path);
  try {
    return RobotModel(params);
  } catch (const ModelError& e) {
    throw InputError(join_path(path, e.field()), e.reason());
  }
}

nlohmann::json robot_to_json(const RobotParams& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, member] : kScalars) j[name] = params.*member;
  j[kInertia] = to_json(params.platform_inertia);
  return j;
}

}  // namespace psplab
