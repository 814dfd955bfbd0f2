#include "server/io/params_json.hpp"

#include "engine/trajectory.hpp"
#include "server/io/robot_json.hpp"

namespace psplab {

using nlohmann::json;

json param_spec_json(const ParamSpec& spec) {
  return {{"name", spec.name},
          {"unit", spec.unit},
          {"min", spec.min},
          {"max", spec.max},
          {"min_exclusive", spec.min_exclusive},
          {"max_exclusive", spec.max_exclusive},
          {"default", spec.default_value},
          {"integer", spec.integer},
          {"meaning", spec.meaning}};
}

json params_schema_json() {
  json controllers = json::object();
  for (std::string_view kind : controller_kinds()) {
    json specs = json::array();
    for (const ParamSpec& spec : make_controller(kind)->param_specs()) specs.push_back(param_spec_json(spec));
    controllers[std::string(kind)] = specs;
  }
  json presets = json::object();
  for (std::string_view kind : controller_kinds()) {
    json list = json::array();
    for (const ControllerPreset& preset : controller_presets(kind)) {
      json values = json::object();
      for (const auto& [name, value] : preset_values(kind, preset.name)) values[name] = value;
      list.push_back({{"name", preset.name}, {"meaning", preset.meaning}, {"params", values}});
    }
    presets[std::string(kind)] = list;
  }
  json trajectories = json::array();
  for (std::string_view kind : trajectory_kinds()) trajectories.push_back(kind);
  return {{"controllers", controllers},
          {"presets", presets},
          {"robot", robot_to_json(RobotParams{})},
          {"trajectories", trajectories}};
}

}  // namespace psplab
