#pragma once
// RobotParams ↔ JSON: every parameter by its RobotParams name, SI units; unknown keys refused.
#include <nlohmann/json.hpp>

#include "engine/robot_model.hpp"

namespace psplab {

/// Applies the fields present in `overrides` (an object) on top of `base`; the model's own
/// validation then runs when the caller builds a RobotModel (errors are prefixed by `path`).
RobotParams apply_robot_overrides(RobotParams base, const nlohmann::json& overrides, const std::string& path);

/// Builds and validates a model from JSON overrides of the defaults; throws InputError.
RobotModel robot_from_json(const nlohmann::json& overrides, const std::string& path);

/// All parameters as a JSON object.
nlohmann::json robot_to_json(const RobotParams& params);

}  // namespace psplab
