#include "server/cli/inspect.hpp"

#include <nlohmann/json.hpp>

#include "engine/dynamics.hpp"
#include "server/cli/exit_code.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"
#include "server/io/params_json.hpp"
#include "server/io/robot_json.hpp"

namespace psplab {
namespace {

using nlohmann::json;

// Bounds of command-line vectors: far outside any 3-PSP workspace, well inside double range.
constexpr double kPositionLimit = 10.0;  // m (actuator positions, tool points)
constexpr double kRateLimit = 100.0;     // m/s
constexpr double kTorqueLimit = 1000.0;  // N·m

json matrix_json(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

RobotModel robot_option(const CliOptions& opts) {
  const auto file = opts.get("robot");
  return file ? robot_from_json(read_json_file(*file, "--robot"), "robot") : RobotModel{};
}

json pose_json(const RobotModel& model, const Vec3& d, const PlatformPose& pose) {
  return {
      {"d", to_json(d)},
      {"motor_angle", to_json(motor_angles(model, d))},
      {"platform",
       {{"centre", to_json(pose.centre)},
        {"rotation", matrix_json(pose.rotation)},
        {"normal", to_json(pose.normal)},
        {"tilt", pose.tilt()},
        {"azimuth", pose.azimuth()},
        {"tilt_deg", pose.tilt() * 180.0 / kPi},
        {"azimuth_deg", pose.azimuth() * 180.0 / kPi}}},
      {"slide", to_json(pose.slide)},
      {"joints", json::array({to_json(pose.joint[0]), to_json(pose.joint[1]), to_json(pose.joint[2])})},
      {"tool", to_json(pose.tool)},
      {"workspace", to_string(check_workspace(model, d, pose))},
  };
}

}  // namespace

int cmd_fk(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"d", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 d = parse_vec3_argument(opts.require("d"), "--d", kPositionLimit);
  out << pose_json(model, d, forward_kinematics(model, d)).dump(2) << "\n";
  return 0;
}

int cmd_ik(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const CliOptions opts(args, {"tool", "from", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 target = parse_vec3_argument(opts.require("tool"), "--tool", kPositionLimit);
  const auto from = opts.get("from");
  const Vec3 start = from ? parse_vec3_argument(*from, "--from", kPositionLimit) : Vec3::Constant(model.params().home);
  const ToolIkResult r = tool_inverse_kinematics(model, target, start);
  json j = {{"target", to_json(target)}, {"iterations", r.iterations}, {"residual", r.residual}};
  if (r.status != Reach::ok) {
    j["error"] = "unreachable";
    j["reason"] = to_string(r.status);
    j["d"] = to_json(r.d);
    out << j.dump(2) << "\n";
    err << "psplab ik: target unreachable: " << to_string(r.status) << "\n";
    return exit_code::unreachable;
  }
  j.update(pose_json(model, r.d, forward_kinematics(model, r.d)));
  out << j.dump(2) << "\n";
  return 0;
}

int cmd_dynamics(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"d", "dd", "tau", "payload", "robot"});
  const RobotModel model = robot_option(opts);
  const Vec3 d = parse_vec3_argument(opts.require("d"), "--d", kPositionLimit);
  const Vec3 dd = parse_vec3_argument(opts.get("dd").value_or("0,0,0"), "--dd", kRateLimit);
  const Vec3 tau = parse_vec3_argument(opts.get("tau").value_or("0,0,0"), "--tau", kTorqueLimit);
  PlantInputs in = nominal_inputs(model);
  if (const auto payload = opts.get("payload"))
    in.payload_mass = read_number(json::parse(*payload, nullptr, false), "--payload", 0.0, 100.0);
  in.motor_torque = tau;
  const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, in.payload_mass);
  Vec3 friction;
  for (int i = 0; i < 3; ++i) friction[i] = friction_torque(in.friction, model.screw_ratio() * dd[i]);
  const Vec3 ddd = forward_dynamics(model, d, dd, in);
  const double kinetic = kinetic_energy(ev, dd);
  const double potential = potential_energy(model, d, ev.pose, in.payload_mass);
  const json j = {
      {"d", to_json(d)},
      {"dd", to_json(dd)},
      {"tau", to_json(tau)},
      {"payload", in.payload_mass},
      {"mass_matrix", matrix_json(ev.terms.mass)},
      {"bias", to_json(ev.terms.bias())},
      {"coriolis", to_json(ev.terms.coriolis)},
      {"gravity", to_json(ev.terms.gravity)},
      {"friction_torque", to_json(friction)},
      {"friction_force", to_json(model.screw_ratio() * friction)},
      {"stop_force", to_json(stop_forces(model, d, dd))},
      {"ddd", to_json(ddd)},
      {"motor_acceleration", to_json(model.screw_ratio() * ddd)},
      {"energy", {{"kinetic", kinetic}, {"potential", potential}, {"total", kinetic + potential}}},
      {"hold_torque", to_json(ev.terms.gravity / model.screw_ratio())},
      {"workspace", to_string(check_workspace(model, d, ev.pose))},
  };
  out << j.dump(2) << "\n";
  return 0;
}

int cmd_params(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {});
  out << params_schema_json().dump(2) << "\n";
  return 0;
}

}  // namespace psplab
