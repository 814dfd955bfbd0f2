#include "engine/dynamics.hpp"

namespace psplab {
namespace {

/// Kane's sums in the platform frame {T}, where R drops out (J_bᵀ M_b J_b is frame-invariant)
/// and the platform inertia is diagonal. With the body Jacobians stacked, S = [J_P'; J_ω'; J_t']
/// (9×3), and W = diag(m_p, I_p, m_t): M_bodies = Sᵀ·W·S, and the generalised force of the
/// body-space forces f (rows: force at P, moment, force at the tool) is Sᵀ·f.
void kane_sums(const RobotParams& p, double payload_mass, const PlatformJacobians& jac,
               const Eigen::Matrix<double, 9, 1>& f, Mat3& mass, Vec3& force) {
  Eigen::Matrix<double, 9, 3> S;
  S << jac.centre, jac.angular, jac.tool;
  Eigen::Matrix<double, 9, 4> WF;  // [W·S | f]
  WF.block<3, 3>(0, 0) = p.platform_mass * jac.centre;
  WF.block<3, 3>(3, 0) = p.platform_inertia.asDiagonal() * jac.angular;
  WF.block<3, 3>(6, 0) = payload_mass * jac.tool;
  WF.col(3) = f;
  Eigen::Matrix<double, 3, 4> sums;
  sums.noalias() = S.transpose() * WF;
  // M is symmetric: keep the lower triangle, mirror it.
  mass << sums(0, 0), sums(1, 0), sums(2, 0), sums(1, 0), sums(1, 1), sums(2, 1), sums(2, 0), sums(2, 1), sums(2, 2);
  force = sums.col(3);
}

/// Body-space bias forces: m_p·a_P, I·α + ω × Iω, m_t·a_t (all from J̇·ḋ, in {T}).
Eigen::Matrix<double, 9, 1> bias_forces(const RobotParams& p, double payload_mass, const PlatformAccelerationBias& ab) {
  const Vec3& I = p.platform_inertia;
  Eigen::Matrix<double, 9, 1> f;
  f << p.platform_mass * ab.centre, I.cwiseProduct(ab.angular) + ab.omega.cross(I.cwiseProduct(ab.omega)),
      payload_mass * ab.tool;
  return f;
}

/// What forward and inverse dynamics need, without the {B} Jacobians: M, and the generalised
/// forces C·q̇ + G − F_ext of everything except the drives and the stops, summed in {T}.
struct Balance {
  Mat3 mass;
  Vec3 passive;
};

Balance balance(const RobotModel& model, const PlatformPose& pose, const Vec3& dd, const PlantInputs& in) {
  const RobotParams& p = model.params();
  const PlatformJacobians jac = platform_jacobians(model, pose);
  const PlatformAccelerationBias ab = platform_acceleration_bias(model, pose, jac, dd);
  const Mat3& R = pose.rotation;
  // Gravity −g·e_z enters like an upward acceleration g·Rᵀe_z of each mass; external forces
  // are rotated into {T} (skipped when zero, which changes nothing).
  const Vec3 up = p.gravity * R.row(2).transpose();
  Eigen::Matrix<double, 9, 1> f = bias_forces(p, in.payload_mass, ab);
  f.segment<3>(0) += p.platform_mass * up;
  f.segment<3>(6) += in.payload_mass * up;
  if ((in.platform_force.array() != 0.0).any()) f.segment<3>(0) -= R.transpose() * in.platform_force;
  if ((in.platform_moment.array() != 0.0).any()) f.segment<3>(3) -= R.transpose() * in.platform_moment;
  if ((in.tool_force.array() != 0.0).any()) f.segment<3>(6) -= R.transpose() * in.tool_force;
  Balance b;
  kane_sums(p, in.payload_mass, jac, f, b.mass, b.passive);
  b.mass.diagonal().array() += model.actuator_mass();
  b.passive.array() += p.gravity * p.carriage_mass;  // carriages lift their own weight directly
  return b;
}

/// Solves M·x = b for symmetric positive definite 3×3 M by M = L·D·Lᵀ (no pivoting needed: M is
/// SPD and dominated by the reflected rotor inertia on its diagonal). Uses the lower triangle.
Vec3 solve_spd(const Mat3& m, const Vec3& b) {
  const double inv0 = 1.0 / m(0, 0);
  const double l10 = m(1, 0) * inv0, l20 = m(2, 0) * inv0;
  const double d1 = m(1, 1) - l10 * m(1, 0);
  const double inv1 = 1.0 / d1;
  const double l21 = (m(2, 1) - l20 * m(1, 0)) * inv1;
  const double d2 = m(2, 2) - l20 * m(2, 0) - l21 * l21 * d1;
  const double y0 = b[0];
  const double y1 = b[1] - l10 * y0;
  const double y2 = b[2] - l20 * y0 - l21 * y1;
  const double x2 = y2 / d2;
  const double x1 = y1 * inv1 - l21 * x2;
  const double x0 = y0 * inv0 - l10 * x1 - l20 * x2;
  return Vec3(x0, x1, x2);
}

}  // namespace

PlantInputs nominal_inputs(const RobotModel& model) {
  PlantInputs in;
  in.payload_mass = model.params().payload_mass;
  in.friction = default_friction(model);
  return in;
}

DynamicsEvaluation evaluate_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, double payload_mass) {
  const RobotParams& p = model.params();
  DynamicsEvaluation ev{forward_kinematics(model, d), {}, {}, {}};
  ev.jac = jacobians(model, ev.pose);
  ev.accel_bias = acceleration_bias(model, ev.pose, ev.jac, dd);
  DynamicsTerms& t = ev.terms;
  kane_sums(p, payload_mass, ev.jac.local, bias_forces(p, payload_mass, ev.accel_bias.local), t.mass, t.coriolis);
  t.mass.diagonal().array() += model.actuator_mass();
  // G = −Σ J_bᵀ m_b g with g = −g·e_z; carriages lift their own weight directly.
  t.gravity =
      p.gravity * (p.platform_mass * ev.jac.centre.row(2).transpose() + payload_mass * ev.jac.tool.row(2).transpose());
  t.gravity.array() += p.gravity * p.carriage_mass;
  return ev;
}

Vec3 actuator_forces(const RobotModel& model, const Vec3& dd, const PlantInputs& in) {
  const double k = model.screw_ratio();
  Vec3 f;
  for (int i = 0; i < 3; ++i) {
    const double torque =
        in.fault_factor[i] * in.motor_torque[i] + in.torque_disturbance[i] - friction_torque(in.friction, k * dd[i]);
    f[i] = k * torque;
  }
  return f;
}

Vec3 external_forces(const DynamicsEvaluation& ev, const PlantInputs& in) {
  return ev.jac.centre.transpose() * in.platform_force + ev.jac.angular.transpose() * in.platform_moment +
         ev.jac.tool.transpose() * in.tool_force;
}

Vec3 stop_forces(const RobotModel& model, const Vec3& d, const Vec3& dd) {
  const RobotParams& p = model.params();
  Vec3 f = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const double over = d[i] - p.stroke_max;
    const double under = d[i] - p.stroke_min;
    if (over > 0) f[i] = std::min(0.0, -p.stop_stiffness * over - p.stop_damping * dd[i]);
    if (under < 0) f[i] = std::max(0.0, -p.stop_stiffness * under - p.stop_damping * dd[i]);
  }
  return f;
}

Vec3 forward_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const PlantInputs& in) {
  return forward_dynamics(model, forward_kinematics(model, d), d, dd, in);
}

Vec3 forward_dynamics(const RobotModel& model, const PlatformPose& pose, const Vec3& d, const Vec3& dd,
                      const PlantInputs& in) {
  const Balance b = balance(model, pose, dd, in);
  const Vec3 rhs = actuator_forces(model, dd, in) + stop_forces(model, d, dd) - b.passive;
  return solve_spd(b.mass, rhs);
}

Vec3 inverse_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd, const PlantInputs& in) {
  const Balance b = balance(model, forward_kinematics(model, d), dd, in);
  const Vec3 required = b.mass * ddd + b.passive - stop_forces(model, d, dd);
  const double k = model.screw_ratio();
  Vec3 tau;
  for (int i = 0; i < 3; ++i)
    tau[i] =
        (required[i] / k - in.torque_disturbance[i] + friction_torque(in.friction, k * dd[i])) / in.fault_factor[i];
  return tau;
}

double kinetic_energy(const DynamicsEvaluation& ev, const Vec3& dd) { return 0.5 * dd.dot(ev.terms.mass * dd); }

double potential_energy(const RobotModel& model, const Vec3& d, const PlatformPose& pose, double payload_mass) {
  const RobotParams& p = model.params();
  return p.gravity * (p.platform_mass * pose.centre.z() + payload_mass * pose.tool.z() + p.carriage_mass * d.sum());
}

}  // namespace psplab
