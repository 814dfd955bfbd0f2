#pragma once
// The unchanging description of the 3-PSP robot: geometry, drives and rigid bodies
// (docs/model.md §1–3). Built once from RobotParams, validated, then passed by const reference to
// every kinematics and dynamics function, as MuJoCo passes mjModel.
#include <array>
#include <string>

#include "engine/field_error.hpp"
#include "engine/types.hpp"

namespace psplab {

/// Every configurable number of the robot, SI units, defaults from docs/model.md §1–3.
struct RobotParams {
  // --- geometry (docs/model.md §1) ---
  double base_radius = 0.20;             ///< r_b [m]: circumradius of the base triangle of actuator axes.
  double leg_angle_offset = 0.0;         ///< α_1 [rad]: leg i sits at α_i = α_1 + (i−1)·120° about base z.
  double stroke_min = 0.05;              ///< lower end of actuator travel d_i [m].
  double stroke_max = 0.45;              ///< upper end of actuator travel d_i [m].
  double home = 0.25;                    ///< home actuator position [m], all three legs.
  double arm_length = 0.30;              ///< L_arm [m]: star arm length from P.
  double slide_min = 0.05;               ///< smallest passive slide s_i [m] the sleeve allows.
  double tool_offset = 0.15;             ///< t_tool [m]: tool tip at (0, 0, t_tool) in {T}.
  double tilt_max = 30.0 * kPi / 180.0;  ///< θ_max [rad]: tilt the spherical joints allow.

  // --- drives (docs/model.md §2) ---
  double screw_lead = 0.01;         ///< ball-screw lead [m/rev].
  double rotor_inertia = 3e-5;      ///< J_m [kg·m²]: rotor + screw about the screw axis.
  double viscous_friction = 1e-4;   ///< b_m [N·m·s/rad] at the motor.
  double coulomb_friction = 0.005;  ///< τ_c [N·m] at the motor, smoothed by tanh(ω/ω_c).
  double coulomb_smoothing = 0.5;   ///< ω_c [rad/s]: tanh smoothing rate of Coulomb friction.
  double torque_max = 0.5;          ///< τ_max [N·m]: motor torque saturation.

  // --- rigid bodies (docs/model.md §3) ---
  double platform_mass = 1.5;               ///< m_p [kg], centre of mass at P.
  Vec3 platform_inertia{0.02, 0.02, 0.04};  ///< principal inertia in {T} about P [kg·m²].
  double payload_mass = 0.5;                ///< m_t [kg], point mass at the tool tip.
  double carriage_mass = 0.4;               ///< m_s [kg], each carriage, moves with d_i.
  double gravity = 9.81;                    ///< g [m/s²], acting along −z of {B}.

  // --- stroke hard stops (psplab's choice of numbers; docs/model.md §3) ---
  double stop_stiffness = 1e6;  ///< [N/m] spring beyond the stroke ends.
  double stop_damping = 2e3;    ///< [N·s/m] damper beyond the stroke ends (pushes only).

  bool operator==(const RobotParams&) const = default;
};

/// Thrown when a parameter is out of its range; what() names the field and the limit.
class ModelError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// Validated robot description plus constants derived once from it.
class RobotModel {
 public:
  /// Validates `params`; throws ModelError naming the first bad field.
  explicit RobotModel(const RobotParams& params = {});

  const RobotParams& params() const { return params_; }

  /// Base point of actuator axis i at d = 0, {B} [m].
  const Vec3& base_point(int i) const { return base_points_[i]; }
  /// Arm direction u_i in {T} (unit, in the platform plane).
  const Vec3& arm_dir(int i) const { return arm_dirs_[i]; }
  /// In-plane normal to the arm v_i = e_z × u_i in {T} (unit).
  const Vec3& arm_normal(int i) const { return arm_normals_[i]; }
  /// Screw ratio κ = 2π / lead [rad/m]: Θ = κ·d.
  double screw_ratio() const { return screw_ratio_; }
  /// Constant diagonal of M from carriage mass and reflected rotor inertia [kg].
  double actuator_mass() const { return actuator_mass_; }
  /// cos θ_max: the tilt limit as a bound on the normal, θ ≤ θ_max ⇔ n_z ≥ cos θ_max.
  double cos_tilt_max() const { return cos_tilt_max_; }

 private:
  RobotParams params_;
  std::array<Vec3, 3> base_points_;
  std::array<Vec3, 3> arm_dirs_;
  std::array<Vec3, 3> arm_normals_;
  double screw_ratio_;
  double actuator_mass_;
  double cos_tilt_max_;
};

}  // namespace psplab
