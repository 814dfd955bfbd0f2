#pragma once
// Force-like disturbances from JSON (scenario timelines, later the REST API).
#include <nlohmann/json.hpp>
#include <string>

#include "engine/disturbance.hpp"

namespace psplab {

/// {"channel", "profile", "force" | "torque", "moment", "duration", "frequency"} starting at
/// `start` [s]; throws InputError naming the field, the value and the limit.
Disturbance parse_disturbance(const nlohmann::json& j, const std::string& path, double start);

}  // namespace psplab
