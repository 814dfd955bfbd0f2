#pragma once
// Drive model of one actuator: motor → ball screw → carriage (docs/model.md §2).
#include "engine/robot_model.hpp"

namespace psplab {

/// Friction coefficients at the motor; a copy lives in the mutable plant inputs so that a
/// friction change (parameter variation) can be applied at run time.
struct MotorFriction {
  double viscous = 0;      ///< b_m [N·m·s/rad]
  double coulomb = 0;      ///< τ_c [N·m]
  double smoothing = 0.5;  ///< ω_c [rad/s] of τ_c·tanh(ω/ω_c)
};

/// The model's friction defaults.
MotorFriction default_friction(const RobotModel& model);

/// Motor angles Θ [rad] of actuator positions d [m]: Θ = 2π·d / lead (also maps ḋ → Θ̇).
inline Vec3 motor_angles(const RobotModel& model, const Vec3& d) { return model.screw_ratio() * d; }

/// Friction torque [N·m] opposing motor rate ω [rad/s]: b_m·ω + τ_c·tanh(ω/ω_c).
double friction_torque(const MotorFriction& friction, double motor_rate);

/// Clamps a commanded torque to ±τ_max [N·m].
double saturate_torque(const RobotModel& model, double torque);

}  // namespace psplab
