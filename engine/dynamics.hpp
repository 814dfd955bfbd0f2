#pragma once
// Rigid-body dynamics of the 3-PSP robot in actuator space (docs/model.md §3, paper eq. 1):
//   M(q)·q̈ + C(q, q̇)·q̇ + G(q) = F_act + F_ext + F_stop,   q = d [m].
// Bodies: platform (m_p, I_p at P), payload point mass m_t at the tool tip, three carriages m_s,
// three rotors J_m. Kane's form: M = Σ J_bᵀ M_b J_b + (m_s + J_m κ²)·I, C·q̇ = Σ J_bᵀ(M_b J̇_b q̇ + ω×Iω).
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
/// The same at a `pose` already known: forward_kinematics(model, d).
Vec3 forward_dynamics(const RobotModel& model, const PlatformPose& pose, const Vec3& d, const Vec3& dd,
                      const PlantInputs& in);

/// Inverse dynamics: the commanded motor torques τ [N·m] (before saturation, fault factor
/// applied) that produce accelerations ddd [m/s²] at (d, dd) under the other inputs.
/// Inverse of forward_dynamics where every fault factor is > 0.
Vec3 inverse_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd, const PlantInputs& in);

/// Kinetic energy ½ q̇ᵀ M q̇ [J] (platform, payload, carriages, rotors).
double kinetic_energy(const DynamicsEvaluation& ev, const Vec3& dd);
/// Gravitational potential energy [J] relative to the base plane.
double potential_energy(const RobotModel& model, const Vec3& d, const PlatformPose& pose, double payload_mass);

}  // namespace psplab
