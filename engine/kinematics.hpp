#pragma once
// Position, velocity and acceleration kinematics of the 3-PSP robot (docs/model.md §1).
// All quantities in the base frame {B} unless said otherwise; d are the actuator positions [m].
#include <cmath>

#include "engine/robot_model.hpp"

namespace psplab {

/// Platform pose and leg state that forward kinematics derives from d.
struct PlatformPose {
  Vec3 centre;    ///< P [m], {B}: platform centre (and its centre of mass).
  Mat3 rotation;  ///< R: {T} → {B}. R = Rz(φ)·Ry(θ)·Rz(−φ) (zero torsion).
  Vec3 normal;    ///< n = R·e_z, unit, n_z > 0.
  Vec3 joint[3];  ///< S_i [m], {B}: spherical-joint centres (base point + d_i·e_z).
  Vec3 arm[3];    ///< w_i = R·u_i, unit: arm directions in {B}.
  Vec3 slide;     ///< s_i [m]: passive slide, S_i = P + s_i·w_i.
  Vec3 tool;      ///< tool tip [m], {B}: P + t_tool·n.

  /// θ [rad] = acos(n_z), angle between platform normal and base z (computed from `normal`;
  /// limit checks compare n_z with cos θ_max instead).
  double tilt() const { return std::atan2(std::hypot(normal.x(), normal.y()), normal.z()); }
  /// φ [rad] = atan2(n_y, n_x), direction the platform tilts toward (0 at θ = 0).
  double azimuth() const { return (normal.x() == 0.0 && normal.y() == 0.0) ? 0.0 : std::atan2(normal.y(), normal.x()); }
};

/// Closed-form forward kinematics d → pose (docs/model.md §1). Defined for any finite d.
PlatformPose forward_kinematics(const RobotModel& model, const Vec3& d);
/// The same, written into `pose` (the integrator's stages fill their buffers in place).
void forward_kinematics(const RobotModel& model, const Vec3& d, PlatformPose& pose);

/// Closed-form inverse kinematics of the platform: height z of P [m], tilt θ [rad] and
/// azimuth φ [rad] → actuator positions d [m]. P_xy follows from the parasitic-motion relation.
Vec3 platform_inverse_kinematics(const RobotModel& model, double z, double tilt, double azimuth);

/// Why a pose is outside the workspace (or a solve failed).
enum class Reach {
  ok,
  stroke,         ///< some d_i outside [stroke_min, stroke_max]
  slide,          ///< some s_i outside [slide_min, arm_length]
  tilt,           ///< θ > tilt_max
  not_converged,  ///< Newton did not converge (target too far from start or not reachable)
};
const char* to_string(Reach r);

/// Checks a pose (and its d) against stroke, slide range and tilt limit; first failure wins.
Reach check_workspace(const RobotModel& model, const Vec3& d, const PlatformPose& pose);

/// Result of tool-space inverse kinematics.
struct ToolIkResult {
  Reach status = Reach::not_converged;  ///< ok, or why the target is unreachable.
  Vec3 d = Vec3::Zero();                ///< solution [m] (last iterate when not ok).
  int iterations = 0;                   ///< Newton iterations used.
  double residual = 0;                  ///< |tool(d) − target| [m] at the end.
  PlatformPose pose{};                  ///< forward_kinematics of d.
};

/// Tool-space IK by Newton from `start`: finds d with tool(d) = target, then checks the
/// workspace. Converges in 2–4 iterations from a near start (the previous solution). When
/// Newton fails from a far start, it walks the tool tip from start to target in 16 steps; a walk
/// that cannot finish reports the first workspace limit it crossed (or not_converged).
ToolIkResult tool_inverse_kinematics(const RobotModel& model, const Vec3& target, const Vec3& start,
                                     int max_iterations = 30, double tolerance = 1e-13);

/// Velocity kinematics at one pose: Jacobians with respect to ḋ, analytic, from the leg
/// constraints S_i − P − s_i·w_i = 0 projected on n and R·v_i (which removes ṡ_i):
///   n·Ṗ − s_i (R v_i)·ω = n_z ḋ_i,   (R v_i)·Ṗ + s_i n·ω = (R v_i)_z ḋ_i,   i.e. K·[Ṗ; ω] = L·ḋ.
/// In the platform frame (Ṗ' = RᵀṖ, ω' = Rᵀω; n → e_z, R v_i → v_i) K splits into two 3×3
/// systems: the normal rows [1, −s_i v_iᵀ] act on (Ṗ'_z, ω'_x, ω'_y) only, the in-plane rows
/// [v_iᵀ, s_i] on (Ṗ'_x, Ṗ'_y, ω'_z) only.
struct PlatformJacobians {
  Mat3 centre;           ///< RᵀJ_P [m/m]: Ṗ' = Rᵀ·Ṗ, {T}.
  Mat3 angular;          ///< RᵀJ_ω [rad/m]: ω' = Rᵀ·ω, {T}.
  Mat3 tool;             ///< RᵀJ_t [m/m]: tool-tip velocity in {T}.
  Mat3 normal_inverse;   ///< inverse of the normal rows (unknowns Ṗ'_z, ω'_x, ω'_y), reused for J̇·ḋ.
  Mat3 inplane_inverse;  ///< inverse of the in-plane rows (unknowns Ṗ'_x, Ṗ'_y, ω'_z), reused for J̇·ḋ.
};

/// Jacobians in {B}, with their platform-frame factors.
struct Jacobians {
  Mat3 centre;              ///< J_P [m/m]: Ṗ = J_P·ḋ, {B}.
  Mat3 angular;             ///< J_ω [rad/m]: ω = J_ω·ḋ, ω in {B}.
  Mat3 tool;                ///< J_t [m/m]: tool-tip velocity = J_t·ḋ, {B}.
  PlatformJacobians local;  ///< the same in {T} (J = R·J'), and the factorised constraint blocks.
};

/// Platform-frame Jacobians at `pose` (from forward_kinematics of the same d): the cheap part.
PlatformJacobians platform_jacobians(const RobotModel& model, const PlatformPose& pose);
/// The same, written into `jac`.
void platform_jacobians(const RobotModel& model, const PlatformPose& pose, PlatformJacobians& jac);

/// Jacobians at `pose` (from forward_kinematics of the same d).
Jacobians jacobians(const RobotModel& model, const PlatformPose& pose);

/// J̇·ḋ in the platform frame {T}: each field is Rᵀ times the AccelerationBias field of that name.
struct PlatformAccelerationBias {
  Vec3 centre;   ///< Rᵀ·J̇_P·ḋ [m/s²].
  Vec3 angular;  ///< Rᵀ·J̇_ω·ḋ [rad/s²].
  Vec3 tool;     ///< Rᵀ·J̇_t·ḋ [m/s²].
  Vec3 omega;    ///< ω' = Rᵀ·ω [rad/s].
};

/// Velocity-product accelerations J̇·ḋ: what P̈, ω̇ and the tool acceleration are when d̈ = 0.
struct AccelerationBias {
  Vec3 centre;                     ///< J̇_P·ḋ [m/s²], {B}.
  Vec3 angular;                    ///< J̇_ω·ḋ [rad/s²], {B}.
  Vec3 tool;                       ///< J̇_t·ḋ [m/s²], {B} (includes ω × (ω × r)).
  Vec3 omega;                      ///< ω = J_ω·ḋ [rad/s], {B} (a by-product, needed by the dynamics).
  PlatformAccelerationBias local;  ///< the same in {T}.
};

/// J̇·ḋ in {T} for actuator velocity `dd` [m/s], from the twice-differentiated constraints.
PlatformAccelerationBias platform_acceleration_bias(const RobotModel& model, const PlatformPose& pose,
                                                    const PlatformJacobians& jac, const Vec3& dd);

/// J̇·ḋ at `pose` for actuator velocity `dd` [m/s], from the twice-differentiated constraints.
AccelerationBias acceleration_bias(const RobotModel& model, const PlatformPose& pose, const Jacobians& jac,
                                   const Vec3& dd);

}  // namespace psplab
