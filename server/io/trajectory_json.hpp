#pragma once
// Trajectories from JSON: {"kind": …, its parameters…, "ramp_in": s}. Used by scenario files.
// "ramp_in" defaults to kDefaultRampIn (0.5 s): every trajectory leaves rest smoothly, and a change of
// trajectory during a run is blended in over the same time; "ramp_in": 0 is the paper's jump start.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/simulation.hpp"
#include "engine/trajectory.hpp"

namespace psplab {

/// Builds and validates a trajectory; throws InputError naming the field under `path`.
/// Wrapped in RampIn unless "ramp_in" is 0.
std::shared_ptr<const Trajectory> parse_trajectory(const nlohmann::json& j, const std::string& path);

/// The object's "ramp_in" [s] in [0, 3600], kDefaultRampIn when absent.
double parse_ramp_in(const nlohmann::json& j, const std::string& path);

/// A change of trajectory during a run: the trajectory, joined over its ramp_in.
SetTrajectory parse_trajectory_change(const nlohmann::json& j, const std::string& path);

/// The object parse_trajectory() reads back to the same trajectory, bit for bit: "kind", every
/// parameter, and "ramp_in" (the RampIn's time, 0 for a bare kind). Throws std::invalid_argument for
/// what that format cannot describe: a Transition, a RampIn around anything but one of the kinds.
nlohmann::json trajectory_to_json(const Trajectory& trajectory);

}  // namespace psplab
