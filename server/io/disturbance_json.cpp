#include "server/io/disturbance_json.hpp"

#include <cmath>
#include <limits>

#include "server/io/json_input.hpp"

namespace psplab {

using nlohmann::json;

Disturbance parse_disturbance(const json& j, const std::string& path, double start) {
  require_keys(j, path, {"channel", "profile", "duration", "force", "moment", "torque", "frequency"});
  Disturbance d;
  d.start = start;
  d.channel = read_enum<DisturbanceChannel>(required_field(j, "channel", path), join_path(path, "channel"),
                                            {{"platform_wrench", DisturbanceChannel::platform_wrench},
                                             {"tool_force", DisturbanceChannel::tool_force},
                                             {"motor_torque", DisturbanceChannel::motor_torque}});
  d.profile = read_enum<DisturbanceProfile>(required_field(j, "profile", path), join_path(path, "profile"),
                                            {{"impulse", DisturbanceProfile::impulse},
                                             {"step", DisturbanceProfile::step},
                                             {"sine", DisturbanceProfile::sine}});
  d.duration = d.profile == DisturbanceProfile::impulse ? 0.05 : std::numeric_limits<double>::infinity();
  optional_field(j, "duration", path,
                 [&](const json& v, const std::string& f) { d.duration = read_number(v, f, 1e-4, 1e6); });
  const bool torque = d.channel == DisturbanceChannel::motor_torque;
  const char* amplitude = torque ? "torque" : "force";
  if (j.contains(torque ? "force" : "torque"))
    throw InputError(
        join_path(path, torque ? "force" : "torque"),
        std::string("does not apply to channel ") + std::string(to_string(d.channel)) + " (use \"" + amplitude + "\")");
  d.force = read_vec3(required_field(j, amplitude, path), join_path(path, amplitude));
  const double limit = torque ? 10.0 : 1000.0;
  if (d.force.cwiseAbs().maxCoeff() > limit)
    throw InputError(
        join_path(path, amplitude),
        "each component must be within ±" + std::to_string(static_cast<int>(limit)) + (torque ? " N·m" : " N"));
  optional_field(j, "moment", path, [&](const json& v, const std::string& f) {
    if (d.channel != DisturbanceChannel::platform_wrench) throw InputError(f, "only for channel platform_wrench");
    d.moment = read_vec3(v, f);
    if (d.moment.cwiseAbs().maxCoeff() > 100.0) throw InputError(f, "each component must be within ±100 N·m");
  });
  optional_field(j, "frequency", path,
                 [&](const json& v, const std::string& f) { d.frequency = read_number(v, f, 1e-3, 500); });
  return d;
}

json disturbance_to_json(const Disturbance& d) {
  json j = {{"channel", to_string(d.channel)},
            {"profile", to_string(d.profile)},
            {d.channel == DisturbanceChannel::motor_torque ? "torque" : "force", to_json(d.force)},
            {"frequency", d.frequency}};
  if (d.channel == DisturbanceChannel::platform_wrench) j["moment"] = to_json(d.moment);
  if (!(std::isinf(d.duration) && d.profile != DisturbanceProfile::impulse)) j["duration"] = d.duration;
  return j;
}

}  // namespace psplab
