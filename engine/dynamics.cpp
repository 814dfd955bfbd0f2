#include "engine/dynamics.hpp"

namespace psplab {
namespace {

/// Σ_b J_b'ᵀ·f_b: the generalised force [N] of body-space forces in {T}: a force at P, a moment on
/// the platform, a force at the tool tip (Kane's sums are frame-invariant, so {T} serves).
Vec3 generalised(const PlatformJacobians& jac, const Vec3& at_centre, const Vec3& moment, const Vec3& at_tool) {
  Vec3 f;
  f.noalias() = jac.centre.transpose() * at_centre;
  f.noalias() += jac.angular.transpose() * moment;
  f.noalias() += jac.tool.transpose() * at_tool;
  return f;
}

/// M = Σ_b J_b'ᵀ·M_b·J_b' + (m_s + J_m κ²)·I in {T}, where the platform inertia is diagonal;
/// the lower triangle is summed and mirrored, so M is exactly symmetric.
Mat3 mass_matrix(const RobotModel& model, double payload_mass, const PlatformJacobians& jac) {
  const RobotParams& p = model.params();
  const Vec3& I = p.platform_inertia;
  Mat3 mass;
  for (int j = 0; j < 3; ++j)
    for (int i = j; i < 3; ++i) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k)
        sum += p.platform_mass * jac.centre(k, i) * jac.centre(k, j) + I[k] * jac.angular(k, i) * jac.angular(k, j) +
               payload_mass * jac.tool(k, i) * jac.tool(k, j);
      mass(i, j) = sum;
      mass(j, i) = sum;
    }
  mass.diagonal().array() += model.actuator_mass();
  return mass;
}

/// C·q̇ [N]: the generalised body-space bias forces m_p·a_P, I·α + ω × Iω, m_t·a_t (all from J̇·ḋ, {T}).
Vec3 bias_forces(const RobotParams& p, double payload_mass, const PlatformJacobians& jac,
                 const PlatformAccelerationBias& ab) {
  const Vec3& I = p.platform_inertia;
  return generalised(jac, p.platform_mass * ab.centre,
                     I.cwiseProduct(ab.angular) + ab.omega.cross(I.cwiseProduct(ab.omega)), payload_mass * ab.tool);
}

}  // namespace

MassFactor::MassFactor(const Mat3& m) {
  const double minor2 = m(0, 0) * m(1, 1) - m(1, 0) * m(1, 0);      // Δ₂
  const double cofactor20 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);  // of m₂₀
  const double minor3 = minor2 * m(2, 2) + m(2, 0) * cofactor20 - m(0, 0) * m(2, 1) * m(2, 1) +
                        m(1, 0) * m(2, 0) * m(2, 1);  // Δ₃ = det M
  const double inverse_all = 1.0 / (m(0, 0) * minor2 * minor3);
  inv0_ = minor2 * minor3 * inverse_all;             // 1/m₀₀
  inv1_ = m(0, 0) * m(0, 0) * minor3 * inverse_all;  // m₀₀/Δ₂
  inv2_ = minor2 * minor2 * m(0, 0) * inverse_all;   // Δ₂/Δ₃
  l10_ = m(1, 0) * inv0_;
  l20_ = m(2, 0) * inv0_;
  l21_ = (m(2, 1) - l20_ * m(1, 0)) * inv1_;
}

Vec3 MassFactor::solve(const Vec3& b) const {
  const double y1 = b[1] - l10_ * b[0];
  const double y2 = b[2] - l20_ * b[0] - l21_ * y1;
  const double x2 = y2 * inv2_;
  const double x1 = y1 * inv1_ - l21_ * x2;
  const double x0 = b[0] * inv0_ - l10_ * x1 - l20_ * x2;
  return Vec3(x0, x1, x2);
}

PlantInputs nominal_inputs(const RobotModel& model) {
  PlantInputs in;
  in.payload_mass = model.params().payload_mass;
  in.friction = default_friction(model);
  return in;
}

bool PositionTerms::hold_for(const PlantInputs& in) const {
  return in.payload_mass == payload_mass && in.platform_force == platform_force &&
         in.platform_moment == platform_moment && in.tool_force == tool_force;
}

namespace {

/// Everything of `at` but the pose, from its pose, for the payload and wrench of `in`.
void fill_position_terms(const RobotModel& model, const PlantInputs& in, PositionTerms& at) {
  const RobotParams& p = model.params();
  platform_jacobians(model, at.pose, at.jac);
  at.mass = mass_matrix(model, in.payload_mass, at.jac);
  at.factor = MassFactor(at.mass);
  // Gravity −g·e_z enters like an upward acceleration g·Rᵀe_z of each mass; external forces are
  // rotated into {T} (skipped when zero, which changes nothing).
  const Mat3& R = at.pose.rotation;
  const Vec3 up = p.gravity * R.row(2).transpose();
  Vec3 at_centre = p.platform_mass * up;
  Vec3 moment = Vec3::Zero();
  Vec3 at_tool = in.payload_mass * up;
  if ((in.platform_force.array() != 0.0).any()) at_centre -= R.transpose() * in.platform_force;
  if ((in.platform_moment.array() != 0.0).any()) moment -= R.transpose() * in.platform_moment;
  if ((in.tool_force.array() != 0.0).any()) at_tool -= R.transpose() * in.tool_force;
  at.static_force = generalised(at.jac, at_centre, moment, at_tool);
  at.static_force.array() += p.gravity * p.carriage_mass;  // carriages lift their own weight directly
  at.payload_mass = in.payload_mass;
  at.platform_force = in.platform_force;
  at.platform_moment = in.platform_moment;
  at.tool_force = in.tool_force;
  at.remembered_velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace

PositionTerms position_terms(const RobotModel& model, const PlatformPose& pose, const PlantInputs& in) {
  PositionTerms at;
  at.pose = pose;
  fill_position_terms(model, in, at);
  return at;
}

void position_terms(const RobotModel& model, const Vec3& d, const PlantInputs& in, PositionTerms& at) {
  forward_kinematics(model, d, at.pose);
  fill_position_terms(model, in, at);
}

Vec3 velocity_product_forces(const RobotModel& model, const PositionTerms& at, const Vec3& dd) {
  if (dd == at.remembered_velocity) return at.remembered_velocity_product;
  return bias_forces(model.params(), at.payload_mass, at.jac, platform_acceleration_bias(model, at.pose, at.jac, dd));
}

void remember_velocity_product(const RobotModel& model, PositionTerms& at, const Vec3& dd) {
  at.remembered_velocity_product = velocity_product_forces(model, at, dd);
  at.remembered_velocity = dd;
}

DynamicsEvaluation evaluate_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, double payload_mass) {
  const RobotParams& p = model.params();
  DynamicsEvaluation ev{forward_kinematics(model, d), {}, {}, {}};
  ev.jac = jacobians(model, ev.pose);
  ev.accel_bias = acceleration_bias(model, ev.pose, ev.jac, dd);
  DynamicsTerms& t = ev.terms;
  t.mass = mass_matrix(model, payload_mass, ev.jac.local);
  t.coriolis = bias_forces(p, payload_mass, ev.jac.local, ev.accel_bias.local);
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

Vec3 forward_dynamics(const RobotModel& model, const PositionTerms& at, const Vec3& d, const Vec3& dd,
                      const PlantInputs& in) {
  const Vec3 rhs = actuator_forces(model, dd, in) + stop_forces(model, d, dd) - at.static_force -
                   velocity_product_forces(model, at, dd);
  return at.factor.solve(rhs);
}

Vec3 forward_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const PlantInputs& in) {
  return forward_dynamics(model, position_terms(model, forward_kinematics(model, d), in), d, dd, in);
}

Vec3 inverse_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd, const PlantInputs& in) {
  const PositionTerms at = position_terms(model, forward_kinematics(model, d), in);
  const Vec3 required =
      at.mass * ddd + at.static_force + velocity_product_forces(model, at, dd) - stop_forces(model, d, dd);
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
