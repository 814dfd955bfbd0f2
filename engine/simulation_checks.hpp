#pragma once
// The range and consistency checks that a simulation's construction, its changes and its
// checkpoints share (simulation.cpp, simulation_changes.cpp, simulation_checkpoint.cpp); not for
// use outside engine/simulation*.cpp. Each throws SimulationError naming the field.
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

#include "engine/simulation.hpp"

namespace psplab::simulation_checks {

/// Throws SimulationError(field, message) unless `ok` (builds no string when ok: checks run on the loop).
inline void require(bool ok, std::string_view field, std::string_view message) {
  if (!ok) throw SimulationError(std::string(field), std::string(message));
}

/// require() of the member `member` of `parent` ("disturbances[2]" + "start").
inline void require(bool ok, std::string_view parent, std::string_view member, std::string_view message) {
  if (!ok) throw SimulationError(std::string(parent) + "." + std::string(member), std::string(message));
}

inline bool in_range(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

/// A compute time given to the step [s] (`field` names it): finite and ≥ 0.
inline void require_compute_time(double seconds, std::string_view field) {
  require(std::isfinite(seconds) && seconds >= 0, field, "must be a time >= 0 s");
}

/// A disturbance's own numbers (`field` names it: "disturbance", "disturbances[2]").
inline void validate_disturbance(const Disturbance& d, std::string_view field) {
  require(std::isfinite(d.start), field, "start", "must be finite");
  require(d.duration > 0 && !std::isnan(d.duration), field, "duration", "must be > 0 s");
  require(d.force.allFinite() && d.moment.allFinite(), field, "force", "must be finite");
  require(d.profile != DisturbanceProfile::sine || in_range(d.frequency, 1e-3, 500.0), field, "frequency",
          "must be in [0.001, 500] Hz");
}

inline void validate_config(const SimulationConfig& c) {
  require(in_range(c.control_period, 1e-4, 0.1), "control_period", "must be in [0.0001, 0.1] s");
  require(c.substeps >= 1 && c.substeps <= 100, "substeps", "must be an integer in [1, 100]");
  require(in_range(c.loop_time_base, 0.0, 1.0), "loop_time_base", "must be in [0, 1] s");
  require(in_range(c.loop_time_per_rule, 0.0, 1.0), "loop_time_per_rule", "must be in [0, 1] s");
}

inline void require_reachable(const RobotModel& model, const Trajectory* trajectory,
                              std::string_view field = "trajectory") {
  require(trajectory != nullptr, field, "is missing");
  if (const auto bad = find_unreachable(model, *trajectory)) {
    std::ostringstream os;
    os << "leaves the workspace at t = " << bad->time << " s, tool point (" << bad->point.x() << ", " << bad->point.y()
       << ", " << bad->point.z() << ") m: " << to_string(bad->reason);
    throw SimulationError(std::string(field), os.str());
  }
}

}  // namespace psplab::simulation_checks
