#include "engine/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

namespace psplab {
namespace {

/// Random tilted states inside the workspace, with rates up to ±0.2 m/s.
struct StateSampler {
  const RobotModel& model;
  std::mt19937_64 rng{11};
  std::pair<Vec3, Vec3> next() {
    std::uniform_real_distribution<double> z(0.18, 0.32), tilt(0.0, 0.4), az(-kPi, kPi), rate(-0.2, 0.2);
    const Vec3 d = platform_inverse_kinematics(model, z(rng), tilt(rng), az(rng));
    return {d, Vec3(rate(rng), rate(rng), rate(rng))};
  }
};

/// Inputs with every disturbance channel active, so each term is exercised.
PlantInputs busy_inputs(const RobotModel& model) {
  PlantInputs in = nominal_inputs(model);
  in.motor_torque = Vec3(0.02, -0.01, 0.03);
  in.fault_factor = Vec3(1.0, 0.7, 0.9);
  in.torque_disturbance = Vec3(0.001, 0.0, -0.002);
  in.platform_force = Vec3(3.0, -2.0, 5.0);
  in.platform_moment = Vec3(0.2, 0.1, -0.3);
  in.tool_force = Vec3(-4.0, 1.0, 2.0);
  in.payload_mass = 1.2;
  return in;
}

/// Independent Newton–Euler formulation: the actuator forces needed for (d, ḋ, d̈), from the
/// leg forces f_i ⊥ w_i that the spherical joints pass to the platform (no moment), then each
/// carriage's and rotor's own equation. Shares only the kinematics with the Lagrangian.
Vec3 newton_euler_actuator_forces(const RobotModel& model, const Vec3& d, const Vec3& dd, const Vec3& ddd,
                                  const PlantInputs& in) {
  const RobotParams& p = model.params();
  const PlatformPose pose = forward_kinematics(model, d);
  const Jacobians jac = jacobians(model, pose);
  const AccelerationBias bias = acceleration_bias(model, pose, jac, dd);
  const Vec3 w = bias.omega;
  const Vec3 a_p = jac.centre * ddd + bias.centre;
  const Vec3 alpha = jac.angular * ddd + bias.angular;
  const Vec3 r_t = p.tool_offset * pose.normal;
  const Vec3 a_t = a_p + alpha.cross(r_t) + w.cross(w.cross(r_t));
  const Vec3 g(0, 0, -p.gravity);
  const Mat3 I = pose.rotation * p.platform_inertia.asDiagonal() * pose.rotation.transpose();

  // Platform + payload: Σf_i = m_p a_P + m_t a_t − (m_p+m_t) g − f_P − f_t;
  // Σ r_i × f_i = Iα + ω×Iω + r_t × m_t (a_t − g) − m_P − r_t × f_t.
  const Vec3 force = p.platform_mass * (a_p - g) + in.payload_mass * (a_t - g) - in.platform_force - in.tool_force;
  const Vec3 moment = I * alpha + w.cross(I * w) + r_t.cross(in.payload_mass * (a_t - g)) - in.platform_moment -
                      r_t.cross(in.tool_force);
  Mat6 A;
  std::array<Vec3, 6> basis;
  for (int i = 0; i < 3; ++i) {
    basis[2 * i] = pose.normal;
    basis[2 * i + 1] = pose.rotation * model.arm_normal(i);
    for (int k = 0; k < 2; ++k) {
      const Vec3& b = basis[2 * i + k];
      A.col(2 * i + k) << b, (pose.slide[i] * pose.arm[i]).cross(b);
    }
  }
  Vec6 rhs;
  rhs << force, moment;
  const Vec6 c = A.partialPivLu().solve(rhs);
  const double k = model.screw_ratio();
  Vec3 f;
  for (int i = 0; i < 3; ++i) {
    const double leg_z = (c[2 * i] * basis[2 * i] + c[2 * i + 1] * basis[2 * i + 1]).z();
    f[i] = p.carriage_mass * (ddd[i] + p.gravity) + leg_z + p.rotor_inertia * k * k * ddd[i];
  }
  return f;
}

TEST(Dynamics, SanityFiguresAtTheDefaults) {
  const RobotModel model;
  const DynamicsEvaluation ev = evaluate_dynamics(model, Vec3::Constant(0.25), Vec3::Zero(), 0.5);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ev.terms.mass(i, i), 12.8, 0.1);
    EXPECT_NEAR(ev.terms.gravity[i] / model.screw_ratio(), 0.017, 0.0005);
  }
  // Total weight carried by the three actuators.
  EXPECT_NEAR(ev.terms.gravity.sum(), 9.81 * (1.5 + 0.5 + 3 * 0.4), 1e-12);
  EXPECT_LE(ev.terms.coriolis.norm(), 1e-15);
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel model;
  StateSampler sampler{model};
  for (int k = 0; k < 200; ++k) {
    const auto [d, dd] = sampler.next();
    const Mat3 M = evaluate_dynamics(model, d, dd, 0.5).terms.mass;
    ASSERT_LE((M - M.transpose()).norm(), 1e-12 * M.norm());
    const Vec3 eig = Eigen::SelfAdjointEigenSolver<Mat3>(M).eigenvalues();
    ASSERT_GT(eig.minCoeff(), model.actuator_mass() - 1e-9);  // never below the drives' own inertia
  }
}

TEST(Dynamics, InverseOfForwardIsIdentity) {
  const RobotModel model;
  StateSampler sampler{model};
  const PlantInputs in = busy_inputs(model);
  for (int k = 0; k < 200; ++k) {
    const auto [d, dd] = sampler.next();
    const Vec3 ddd = forward_dynamics(model, d, dd, in);
    const Vec3 tau = inverse_dynamics(model, d, dd, ddd, in);
    ASSERT_LE((tau - in.motor_torque).norm(), 1e-9 * in.motor_torque.norm()) << "state " << k;
    // and the other way round
    const Vec3 target(0.3, -0.2, 0.1);
    PlantInputs commanded = in;
    commanded.motor_torque = inverse_dynamics(model, d, dd, target, in);
    ASSERT_LE((forward_dynamics(model, d, dd, commanded) - target).norm(), 1e-9 * target.norm());
  }
}

TEST(Dynamics, LagrangianAgreesWithNewtonEuler) {
  const RobotModel model;
  StateSampler sampler{model};
  const PlantInputs in = busy_inputs(model);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> acc(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    const auto [d, dd] = sampler.next();
    const Vec3 ddd(acc(rng), acc(rng), acc(rng));
    const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, in.payload_mass);
    const Vec3 lagrange = ev.terms.mass * ddd + ev.terms.bias() - external_forces(ev, in);
    const Vec3 newton = newton_euler_actuator_forces(model, d, dd, ddd, in);
    ASSERT_LE((lagrange - newton).norm(), 1e-9 * newton.norm()) << "state " << k;
  }
}

TEST(Dynamics, CoriolisAndGravityFollowFromTheEnergies) {
  // Lagrange: C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q and G = ∂V/∂q, by central differences.
  const RobotModel model;
  StateSampler sampler{model};
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const auto [d, dd] = sampler.next();
    const DynamicsEvaluation ev = evaluate_dynamics(model, d, dd, 0.5);
    auto mass = [&](const Vec3& q) { return evaluate_dynamics(model, q, dd, 0.5).terms.mass; };
    auto potential = [&](const Vec3& q) { return potential_energy(model, q, forward_kinematics(model, q), 0.5); };
    const Vec3 mdot_qd = (mass(d + h * dd) - mass(d - h * dd)) * dd / (2 * h);
    Vec3 dT, dV;
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = h * Vec3::Unit(j);
      dT[j] = 0.5 * dd.dot((mass(d + e) - mass(d - e)) * dd) / (2 * h);
      dV[j] = (potential(d + e) - potential(d - e)) / (2 * h);
    }
    const Vec3 coriolis = mdot_qd - dT;
    EXPECT_LE((ev.terms.coriolis - coriolis).norm(), 1e-6 * std::max(1e-3, coriolis.norm())) << k;
    EXPECT_LE((ev.terms.gravity - dV).norm(), 1e-6 * dV.norm()) << k;
  }
}

TEST(Dynamics, ExternalForcesAreTheVirtualWorkOfTheWrench) {
  // A force f at the tool tip equals force f at P plus moment r_t × f.
  const RobotModel model;
  const Vec3 d(0.23, 0.28, 0.26);
  const DynamicsEvaluation ev = evaluate_dynamics(model, d, Vec3::Zero(), 0.5);
  PlantInputs at_tool = nominal_inputs(model), at_centre = at_tool;
  at_tool.tool_force = Vec3(20.0, -5.0, 3.0);
  at_centre.platform_force = at_tool.tool_force;
  at_centre.platform_moment = (ev.pose.tool - ev.pose.centre).cross(at_tool.tool_force);
  EXPECT_LE((external_forces(ev, at_tool) - external_forces(ev, at_centre)).norm(), 1e-12);
}

TEST(Dynamics, StopsOnlyPushBackBeyondTheStroke) {
  const RobotModel model;
  EXPECT_EQ(stop_forces(model, Vec3::Constant(0.25), Vec3::Constant(1.0)), Vec3::Zero());
  const Vec3 f = stop_forces(model, Vec3(0.451, 0.049, 0.25), Vec3(0.0, 0.0, 0.0));
  EXPECT_NEAR(f[0], -1e6 * 0.001, 1e-6);
  EXPECT_NEAR(f[1], 1e6 * 0.001, 1e-6);
  // Leaving the stop fast: the damper does not pull the carriage back in.
  EXPECT_EQ(stop_forces(model, Vec3(0.4501, 0.25, 0.25), Vec3(-5.0, 0, 0))[0], 0.0);
}

TEST(Dynamics, FaultFactorScalesTheMotorTorque) {
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.friction = {};
  in.motor_torque = Vec3::Constant(0.1);
  in.fault_factor = Vec3(1.0, 0.5, 0.0);
  const Vec3 f = actuator_forces(model, Vec3::Zero(), in);
  EXPECT_NEAR(f[0], model.screw_ratio() * 0.1, 1e-12);
  EXPECT_NEAR(f[1], model.screw_ratio() * 0.05, 1e-12);
  EXPECT_EQ(f[2], 0.0);
}

TEST(Dynamics, PositionTermsServeEveryVelocityAtTheirPosition) {
  const RobotModel model;
  StateSampler sampler{model};
  const PlantInputs in = busy_inputs(model);
  for (int k = 0; k < 100; ++k) {
    const auto [d, dd] = sampler.next();
    PositionTerms at;
    position_terms(model, d, in, at);
    EXPECT_TRUE(at.hold_for(in));
    for (const Vec3& rate : {dd, Vec3(-dd), Vec3(0.5 * dd)}) {
      // the terms and Newton–Euler's forces, both from the state alone, agree with each other
      const Vec3 ddd = forward_dynamics(model, at, d, rate, in);
      const Vec3 f = newton_euler_actuator_forces(model, d, rate, ddd, in);
      const Vec3 drives = actuator_forces(model, rate, in) + stop_forces(model, d, rate);
      ASSERT_LE((f - drives).norm(), 1e-9 * drives.norm()) << "state " << k;
    }
    remember_velocity_product(model, at, dd);
    const Vec3 kept = velocity_product_forces(model, at, dd);
    at.remembered_velocity.setConstant(std::nan(""));
    EXPECT_EQ(kept, velocity_product_forces(model, at, dd)) << "the kept C·q̇ is the one computed there";
  }
}

TEST(Dynamics, PositionTermsHoldOnlyForTheirPayloadAndWrench) {
  const RobotModel model;
  const PlantInputs in = busy_inputs(model);
  const PositionTerms at = position_terms(model, forward_kinematics(model, Vec3::Constant(0.25)), in);
  PlantInputs other = in;
  other.motor_torque = Vec3(0.1, 0.1, 0.1);  // drives and friction are not position terms
  other.friction.coulomb = 0.0;
  EXPECT_TRUE(at.hold_for(other));
  for (int change = 0; change < 4; ++change) {
    other = in;
    if (change == 0) other.payload_mass = 2.0;
    if (change == 1) other.platform_force.x() += 1.0;
    if (change == 2) other.platform_moment.z() += 0.1;
    if (change == 3) other.tool_force.y() += 1.0;
    EXPECT_FALSE(at.hold_for(other)) << "change " << change;
  }
}

TEST(Dynamics, MassFactorSolvesTheMassMatrix) {
  const RobotModel model;
  StateSampler sampler{model};
  for (int k = 0; k < 200; ++k) {
    const auto [d, dd] = sampler.next();
    const Mat3 M = evaluate_dynamics(model, d, dd, 1.5).terms.mass;
    const Vec3 b(1.0 + k, -2.0, 0.5 * k);
    const Vec3 x = MassFactor(M).solve(b);
    ASSERT_LE((M * x - b).norm(), 1e-13 * b.norm() * M.norm()) << "state " << k;
  }
}

}  // namespace
}  // namespace psplab
