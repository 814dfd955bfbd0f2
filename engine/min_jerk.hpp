#pragma once
// The minimum-jerk blend s(x) = 10x³ − 15x⁴ + 6x⁵: the smoothest rest-to-rest transition from 0 to 1
// (zero first and second derivative at both ends). Used for waypoint segment timing and for the
// ramp-in time warp (docs/model.md §4).

namespace psplab {

/// The blend and its derivatives with respect to the normalised time x, plus its integral.
struct MinJerkSample {
  double value;              ///< s(x): 0 for x ≤ 0, 1 for x ≥ 1.
  double first_derivative;   ///< ds/dx: 0 outside (0, 1).
  double second_derivative;  ///< d²s/dx²: 0 outside (0, 1).
  double integral;           ///< ∫₀ˣ s(u) du: 0 for x ≤ 0, 1/2 at x = 1, then x − 1/2 beyond.
};

/// Evaluates the minimum-jerk blend at normalised time x, clamped to rest outside [0, 1].
MinJerkSample min_jerk(double x);

}  // namespace psplab
