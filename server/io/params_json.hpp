#pragma once
// What `psplab params` prints and GET /api/v1/schema serves: every controller kind's parameters
// (unit, range, default, meaning) and presets, the robot defaults and the trajectory kinds.
#include <nlohmann/json.hpp>

#include "engine/controller.hpp"

namespace psplab {

/// {"name", "unit", "min", "max", "min_exclusive", "max_exclusive", "default", "integer", "meaning"}.
nlohmann::json param_spec_json(const ParamSpec& spec);

/// {"controllers": {kind: [param_spec_json…]}, "presets": {kind: [{"name", "meaning", "params": {name: value}}]},
/// "robot": RobotParams defaults, "trajectories": [kinds]}.
nlohmann::json params_schema_json();

}  // namespace psplab
