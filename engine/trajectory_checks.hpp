#pragma once
// The range checks of trajectory parameters (trajectory.cpp, trajectory_blend.cpp): a value outside
// its interval throws TrajectoryError naming the field, the interval and the value.
#include <string>
#include <string_view>

namespace psplab::trajectory_checks {

/// Longest period, segment duration, dwell, ramp or blend time [s].
inline constexpr double kMaxDuration = 3600.0;

/// The allowed interval of a scalar parameter: [lo, hi], or (lo, hi] when lo_open.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  std::string_view unit;  ///< appended after the interval, e.g. "m"; empty for dimensionless
};

/// [lo, hi] in `unit`.
constexpr Range closed(double lo, double hi, std::string_view unit) { return {lo, hi, false, unit}; }
/// (lo, hi] in `unit`.
constexpr Range left_open(double lo, double hi, std::string_view unit) { return {lo, hi, true, unit}; }

/// Throws TrajectoryError(field, "must be in [lo, hi] unit, got value") unless `value` is finite and in `range`.
void require_in(const std::string& field, double value, const Range& range);

}  // namespace psplab::trajectory_checks
