#pragma once
// Force-like disturbances from JSON (scenario timelines, later the REST API).
#include <nlohmann/json.hpp>
#include <string>

#include "engine/disturbance.hpp"

namespace psplab {

/// {"channel", "profile", "force" | "torque", "moment", "duration", "frequency"} starting at
/// `start` [s]; throws InputError naming the field, the value and the limit.
Disturbance parse_disturbance(const nlohmann::json& j, const std::string& path, double start);

/// The object parse_disturbance() reads back to the same disturbance (its start, id and started
/// aside): "moment" only for platform_wrench, "duration" left out when it is infinite (the parser's
/// default for step and sine).
nlohmann::json disturbance_to_json(const Disturbance& d);

}  // namespace psplab
