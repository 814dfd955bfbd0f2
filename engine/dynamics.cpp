#include "engine/dynamics.hpp"

#include <Eigen/Cholesky>

namespace psplab {

PlantInputs nominal_inputs(const RobotModel& model) {
  PlantInputs in;
  in.payload_mass = model.params().payload_mass;
  in.friction = default_friction(model);
  return in;
}

DynamicsEvaluation evaluate_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd,
                                     double payload_mass) {
  const RobotParams& p = model.params();
  DynamicsEvaluation ev{forward_kinematics(model, d), {}, {}, {}};
  ev.jac = jacobians(model, ev.pose);
  ev.accel_bias = acceleration_bias(model, ev.pose, ev.jac, dd);
  const Mat3& JP = ev.jac.centre;
  const Mat3& Jw = ev.jac.angular;
  const Mat3& Jt = ev.jac.tool;
  const Mat3& R = ev.pose.rotation;
  const Mat3 inertia = R * p.platform_inertia.asDiagonal() * R.transpose();  // about P, {B}
  const Vec3& w = ev.accel_bias.omega;

  DynamicsTerms& t = ev.terms;
  t.mass = p.platform_mass * JP.transpose() * JP + Jw.transpose() * inertia * Jw +
           payload_mass * Jt.transpose() * Jt;
  t.mass.diagonal().array() += model.actuator_mass();
  t.coriolis = p.platform_mass * JP.transpose() * ev.accel_bias.centre +
               Jw.transpose() * (inertia * ev.accel_bias.angular + w.cross(inertia * w)) +
               payload_mass * Jt.transpose() * ev.accel_bias.tool;
  // G = −Σ J_bᵀ m_b g with g = −g·e_z; carriages lift their own weight directly.
  t.gravity = p.gravity * (p.platform_mass * JP.row(2).transpose() + payload_mass * Jt.row(2).transpose());
  t.gravity.array() += p.gravity * p.carriage_mass;
  return ev;
}

Vec3 actuator_forces(const RobotModel& model, const Vec3& dd, const PlantInputs& in) {
  const double k = model.screw_ratio();
  Vec3 f;
  for (int i = 0; i < 3; ++i) {
    const double torque = in.fault_factor[i] * in.motor_torque[i] + in.torque_disturbance[i] -
                          friction_torque(in.friction, k * dd[i]);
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
  const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, in.payload_mass);
  const Vec3 rhs = actuator_forces(model, dd, in) + external_forces(ev, in) + stop_forces(model, d, dd) -
                   ev.terms.bias();
  return ev.terms.mass.llt().solve(rhs);
}

Vec3 inverse_dynamics(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd,
                      const PlantInputs& in) {
  const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, in.payload_mass);
  const Vec3 required = ev.terms.mass * ddd + ev.terms.bias() - external_forces(ev, in) -
                        stop_forces(model, d, dd);
  const double k = model.screw_ratio();
  Vec3 tau;
  for (int i = 0; i < 3; ++i)
    tau[i] = (required[i] / k - in.torque_disturbance[i] + friction_torque(in.friction, k * dd[i])) /
             in.fault_factor[i];
  return tau;
}

double kinetic_energy(const DynamicsEvaluation& ev, const Vec3& dd) {
  return 0.5 * dd.dot(ev.terms.mass * dd);
}

double potential_energy(const RobotModel& model, const Vec3& d, const PlatformPose& pose,
                        double payload_mass) {
  const RobotParams& p = model.params();
  return p.gravity * (p.platform_mass * pose.centre.z() + payload_mass * pose.tool.z() +
                      p.carriage_mass * d.sum());
}

}  // namespace psplab
