#pragma once
// Rigid-body dynamics of the 3-PSP robot in actuator space (docs/model.md §3, paper eq. 1):
//   M(q)·q̈ + C(q, q̇)·q̇ + G(q) = F_act + F_ext + F_stop,   q = d [m].
// Bodies: platform (m_p, I_p at P), payload point mass m_t at the tool tip, three carriages m_s,
// three rotors J_m. Kane's form: M = Σ J_bᵀ M_b J_b + (m_s + J_m κ²)·I, C·q̇ = Σ J_bᵀ(M_b J̇_b q̇ + ω×Iω).
#include <limits>

#include "engine/drive.hpp"
#include "engine/kinematics.hpp"

namespace psplab {

/// Everything outside the state that the dynamics consume at one instant. The simulation
/// fills it from the controller output and the active disturbances (docs/model.md §3).
struct PlantInputs {
  Vec3 motor_torque = Vec3::Zero();        ///< commanded motor torque [N·m], already saturated.
  Vec3 fault_factor = Vec3::Ones();        ///< actuator health in [0, 1] scaling motor_torque.
  Vec3 torque_disturbance = Vec3::Zero();  ///< additive torque at each motor [N·m].
  Vec3 platform_force = Vec3::Zero();      ///< external force at P [N], {B}.
  Vec3 platform_moment = Vec3::Zero();     ///< external moment on the platform [N·m], {B}.
  Vec3 tool_force = Vec3::Zero();          ///< external force at the tool tip [N], {B}.
  double payload_mass = 0.5;               ///< m_t [kg] currently carried at the tool tip.
  MotorFriction friction;                  ///< motor friction in force now.
};

/// The model's nominal inputs: zero torque, full health, nominal payload and friction.
PlantInputs nominal_inputs(const RobotModel& model);

/// Actuator-space dynamic terms at one state.
struct DynamicsTerms {
  Mat3 mass;                                        ///< M(q) [kg], symmetric positive definite.
  Vec3 coriolis;                                    ///< C(q, q̇)·q̇ [N]: Coriolis and centrifugal forces.
  Vec3 gravity;                                     ///< G(q) [N].
  Vec3 bias() const { return coriolis + gravity; }  ///< C·q̇ + G [N].
};

/// Kinematic and dynamic quantities of one state, computed once and shared.
struct DynamicsEvaluation {
  PlatformPose pose;
  Jacobians jac;
  AccelerationBias accel_bias;
  DynamicsTerms terms;
};

/// M(q) = L·D·Lᵀ of a symmetric positive definite 3×3 M, from its lower triangle (no pivoting: M is
/// dominated by the reflected rotor inertia on its diagonal). Factorised once per position; the
/// pivots are D₀ = m₀₀, D₁ = Δ₂/m₀₀, D₂ = Δ₃/Δ₂ (Δₖ the leading minors), so one division inverts all three.
class MassFactor {
 public:
  MassFactor() = default;
  explicit MassFactor(const Mat3& m);
  Vec3 solve(const Vec3& b) const;  ///< M⁻¹·b.

 private:
  double inv0_ = 1, l10_ = 0, l20_ = 0, inv1_ = 1, l21_ = 0, inv2_ = 1;  // 1/D₀, L₁₀, L₂₀, 1/D₁, L₂₁, 1/D₂
};

/// The terms of M(q)·q̈ + C(q, q̇)·q̇ + G(q) = F that depend on the position alone, at one d and for
/// one payload and external wrench. Forward dynamics at any velocity then costs only the
/// velocity-product and drive terms: the integrator's stages that share a position share these.
struct PositionTerms {
  PlatformPose pose;      ///< forward_kinematics(d).
  PlatformJacobians jac;  ///< the Jacobians in {T}.
  Mat3 mass;              ///< M [kg].
  MassFactor factor;      ///< M's factors.
  Vec3 static_force;  ///< G − J_Pᵀf − J_ωᵀm − J_tᵀf_t [N]: gravity and the external wrench, generalised.
  double payload_mass = 0;              ///< m_t [kg] they are for.
  Vec3 platform_force = Vec3::Zero();   ///< f [N], {B}, they are for.
  Vec3 platform_moment = Vec3::Zero();  ///< m [N·m], {B}, they are for.
  Vec3 tool_force = Vec3::Zero();       ///< f_t [N], {B}, they are for.
  /// One velocity [m/s] at this position whose C·q̇ is kept (remember_velocity_product), NaN for none:
  /// the integrator's last stage of a step is the first of the next, with only the torque changed.
  Vec3 remembered_velocity = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 remembered_velocity_product = Vec3::Zero();  ///< C·q̇ [N] at remembered_velocity.
  /// True when `in` has the payload and the external wrench these terms were computed for.
  bool hold_for(const PlantInputs& in) const;
};

/// The position terms at `pose` (forward_kinematics of d) for the payload and wrench of `in`.
PositionTerms position_terms(const RobotModel& model, const PlatformPose& pose, const PlantInputs& in);
/// The position terms at actuator positions d [m], written into `at` (the integrator's buffers).
void position_terms(const RobotModel& model, const Vec3& d, const PlantInputs& in, PositionTerms& at);

/// C(q, q̇)·q̇ [N]: the Coriolis and centrifugal forces at the position of `at`, velocity dd [m/s]
/// (the kept value when dd is the remembered velocity).
Vec3 velocity_product_forces(const RobotModel& model, const PositionTerms& at, const Vec3& dd);
/// Computes C·q̇ at dd and keeps it in `at` for the next evaluation at the same velocity.
void remember_velocity_product(const RobotModel& model, PositionTerms& at, const Vec3& dd);

/// Forward dynamics from the position terms at d (computed for the payload and wrench of `in`):
/// q̈ [m/s²] at velocity dd [m/s], stop forces included.
Vec3 forward_dynamics(const RobotModel& model, const PositionTerms& at, const Vec3& d, const Vec3& dd,
                      const PlantInputs& in);

/// M, C·q̇ and G at positions d [m], velocities dd [m/s], with payload m_t [kg].
DynamicsEvaluation evaluate_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, double payload_mass);

/// Generalised actuator forces [N] of the drives: κ·(fault·τ + τ_dist − friction(κ ḋ)).
Vec3 actuator_forces(const RobotModel& model, const Vec3& dd, const PlantInputs& in);

/// Generalised forces [N] of the external wrench and tool force: J_Pᵀf + J_ωᵀm + J_tᵀf_t.
Vec3 external_forces(const DynamicsEvaluation& ev, const PlantInputs& in);

/// Hard-stop forces [N]: a spring-damper that only pushes back, beyond each stroke end.
Vec3 stop_forces(const RobotModel& model, const Vec3& d, const Vec3& dd);

/// Forward dynamics: q̈ [m/s²] from state, inputs (stop forces included).
Vec3 forward_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const PlantInputs& in);

/// Inverse dynamics: the commanded motor torques τ [N·m] (before saturation, fault factor
/// applied) that produce accelerations ddd [m/s²] at (d, dd) under the other inputs.
/// Inverse of forward_dynamics where every fault factor is > 0.
Vec3 inverse_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd, const PlantInputs& in);

/// Kinetic energy ½ q̇ᵀ M q̇ [J] (platform, payload, carriages, rotors).
double kinetic_energy(const DynamicsEvaluation& ev, const Vec3& dd);
/// Gravitational potential energy [J] relative to the base plane.
double potential_energy(const RobotModel& model, const Vec3& d, const PlatformPose& pose, double payload_mass);

}  // namespace psplab
