#pragma once
// Trajectories from JSON: {"kind": …, its parameters…, "ramp_in": s}. Used by scenario files.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/trajectory.hpp"

namespace psplab {

/// Builds and validates a trajectory; throws InputError naming the field under `path`.
std::shared_ptr<const Trajectory> parse_trajectory(const nlohmann::json& j, const std::string& path);

}  // namespace psplab
