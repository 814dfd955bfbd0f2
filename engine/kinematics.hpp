#pragma once
// Position, velocity and acceleration kinematics of the 3-PSP robot (spec §1).
// All quantities in the base frame {B} unless said otherwise; d are the actuator positions [m].
#include <Eigen/LU>

#include "engine/robot_model.hpp"

namespace psplab {

/// Platform pose and leg state that forward kinematics derives from d.
struct PlatformPose {
  Vec3 centre;        ///< P [m], {B}: platform centre (and its centre of mass).
  Mat3 rotation;      ///< R: {T} → {B}. R = Rz(φ)·Ry(θ)·Rz(−φ) (zero torsion).
  Vec3 normal;        ///< n = R·e_z, unit, n_z > 0.
  double tilt = 0;    ///< θ [rad] = acos(n_z), angle between platform normal and base z.
  double azimuth = 0; ///< φ [rad] = atan2(n_y, n_x), direction the platform tilts toward (0 at θ = 0).
  Vec3 joint[3];      ///< S_i [m], {B}: spherical-joint centres (base point + d_i·e_z).
  Vec3 arm[3];        ///< w_i = R·u_i, unit: arm directions in {B}.
  Vec3 slide;         ///< s_i [m]: passive slide, S_i = P + s_i·w_i.
  Vec3 tool;          ///< tool tip [m], {B}: P + t_tool·n.
};

/// Closed-form forward kinematics d → pose (spec §1). Defined for any finite d.
PlatformPose forward_kinematics(const RobotModel& model, const Vec3& d);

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
};

/// Tool-space IK by Newton from `start`: finds d with tool(d) = target, then checks the
/// workspace. Converges in 2–4 iterations from a near start (the previous solution).
ToolIkResult tool_inverse_kinematics(const RobotModel& model, const Vec3& target, const Vec3& start,
                                     int max_iterations = 30, double tolerance = 1e-13);

/// Velocity kinematics at one pose: Jacobians with respect to ḋ, analytic, from the leg
/// constraints S_i − P − s_i·w_i = 0 projected on n and R·v_i (which removes ṡ_i):
///   n·Ṗ − s_i (R v_i)·ω = n_z ḋ_i,   (R v_i)·Ṗ + s_i n·ω = (R v_i)_z ḋ_i,   i.e. K·[Ṗ; ω] = L·ḋ.
struct Jacobians {
  Mat3 centre;   ///< J_P [m/m]: Ṗ = J_P·ḋ, {B}.
  Mat3 angular;  ///< J_ω [rad/m]: ω = J_ω·ḋ, ω in {B}.
  Mat3 tool;     ///< J_t [m/m]: tool-tip velocity = J_t·ḋ, {B}.
  Eigen::PartialPivLU<Mat6> constraint;  ///< factorised K, reused for the acceleration terms.
};

/// Jacobians at `pose` (from forward_kinematics of the same d).
Jacobians jacobians(const RobotModel& model, const PlatformPose& pose);

/// Velocity-product accelerations J̇·ḋ: what P̈, ω̇ and the tool acceleration are when d̈ = 0.
struct AccelerationBias {
  Vec3 centre;   ///< J̇_P·ḋ [m/s²], {B}.
  Vec3 angular;  ///< J̇_ω·ḋ [rad/s²], {B}.
  Vec3 tool;     ///< J̇_t·ḋ [m/s²], {B} (includes ω × (ω × r)).
  Vec3 omega;    ///< ω = J_ω·ḋ [rad/s], {B} (a by-product, needed by the dynamics).
};

/// J̇·ḋ at `pose` for actuator velocity `dd` [m/s], from the twice-differentiated constraints.
AccelerationBias acceleration_bias(const RobotModel& model, const PlatformPose& pose,
                                   const Jacobians& jac, const Vec3& dd);

}  // namespace psplab
