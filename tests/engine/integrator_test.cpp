#include "engine/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace psplab {
namespace {

/// No friction, gravity as given: a conservative robot.
RobotModel conservative_model(double gravity) {
  RobotParams p;
  p.viscous_friction = 0;
  p.coulomb_friction = 0;
  p.gravity = gravity;
  return RobotModel(p);
}

PlantInputs free_inputs(const RobotModel& model) {
  PlantInputs in = nominal_inputs(model);
  in.friction = {0.0, 0.0, 0.5};
  return in;
}

double total_energy(const RobotModel& model, const RobotState& s, double payload) {
  const DynamicsEvaluation ev = evaluate_dynamics(model, s.position, s.velocity, payload);
  return kinetic_energy(ev, s.velocity) + potential_energy(model, s.position, ev.pose, payload);
}

/// Tilted start (≈ 9°) with a velocity in no special direction.
RobotState tilted_moving_start() {
  RobotState s = state_at_rest(Vec3(0.22, 0.28, 0.24));
  s.velocity = Vec3(0.031, -0.017, 0.022);
  return s;
}

struct DriftRun {
  double max_relative_drift;
  double min_d;
  double travel;
};

DriftRun run_energy(const RobotModel& model, RobotState s, double duration, double h) {
  const PlantInputs in = free_inputs(model);
  const double e0 = total_energy(model, s, in.payload_mass);
  DriftRun r{0.0, 1.0, 0.0};
  const Vec3 start = s.position;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    const StepReport rep = integrate(model, s, in, h);
    EXPECT_EQ(rep.fault, Fault::none);
    for (bool b : rep.at_stop) EXPECT_FALSE(b) << "the window must stay inside the stroke";
    r.max_relative_drift =
        std::max(r.max_relative_drift, std::abs(total_energy(model, s, in.payload_mass) - e0) / std::abs(e0));
    r.min_d = std::min(r.min_d, s.position.minCoeff());
    r.travel = std::max(r.travel, (s.position - start).norm());
  }
  return r;
}

TEST(Integrator, Rk4ConservesEnergyWithoutGravity) {
  const RobotModel model = conservative_model(0.0);
  const DriftRun r = run_energy(model, tilted_moving_start(), 2.0, 0.25e-3);
  EXPECT_LT(r.max_relative_drift, 1e-7);
  EXPECT_GT(r.travel, 0.05) << "the robot must actually move";
}

TEST(Integrator, Rk4ConservesEnergyWithGravity) {
  // Free fall from the tilted start; 0.45 s keeps every actuator above the lower stroke end.
  const RobotModel model = conservative_model(9.81);
  const DriftRun r = run_energy(model, tilted_moving_start(), 0.45, 0.25e-3);
  EXPECT_LT(r.max_relative_drift, 1e-7);
  EXPECT_GT(r.min_d, model.params().stroke_min);
  EXPECT_LT(r.min_d, 0.17) << "gravity must have pulled the platform down";
}

TEST(Integrator, SemiImplicitEulerKeepsEnergyBounded) {
  const RobotModel model = conservative_model(0.0);
  RobotState s = tilted_moving_start();
  const PlantInputs in = free_inputs(model);
  const double e0 = total_energy(model, s, in.payload_mass);
  for (int k = 0; k < 2000; ++k)
    ASSERT_EQ(integrate(model, s, in, 0.25e-3, Integrator::semi_implicit_euler).fault, Fault::none);
  EXPECT_LT(std::abs(total_energy(model, s, in.payload_mass) - e0) / e0, 1e-3);
  EXPECT_NEAR(s.time, 0.5, 1e-12);
}

TEST(Integrator, HoldTorqueHoldsTheHomePose) {
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.motor_torque =
      evaluate_dynamics(model, Vec3::Constant(0.25), Vec3::Zero(), 0.5).terms.gravity / model.screw_ratio();
  RobotState s = state_at_rest(Vec3::Constant(0.25));
  for (int k = 0; k < 4000; ++k) integrate(model, s, in, 0.25e-3);
  EXPECT_LE((s.position - Vec3::Constant(0.25)).norm(), 1e-12);
}

TEST(Integrator, HardStopReportsContactAndHolds) {
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);  // no torque: the platform falls onto the lower stops
  RobotState s = state_at_rest(Vec3::Constant(0.10));
  bool contact = false;
  for (int k = 0; k < 8000; ++k) {
    const StepReport rep = integrate(model, s, in, 0.25e-3);
    ASSERT_EQ(rep.fault, Fault::none) << "at step " << k;
    contact = contact || rep.at_stop[0];
  }
  EXPECT_TRUE(contact);
  EXPECT_NEAR(s.position[0], model.params().stroke_min, 1e-4);  // rests on the stop, slightly in
  EXPECT_LT(s.velocity.norm(), 1e-3);
}

TEST(Integrator, NonFiniteInputIsRefusedAndStateKept) {
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.motor_torque[1] = std::nan("");
  RobotState s = tilted_moving_start();
  const RobotState before = s;
  EXPECT_EQ(integrate(model, s, in, 0.25e-3).fault, Fault::non_finite);
  EXPECT_EQ(s.position, before.position);
  EXPECT_EQ(s.velocity, before.velocity);
  EXPECT_EQ(s.time, before.time);
}

TEST(Integrator, LeavingTheWorkspaceIsAFault) {
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.motor_torque = Vec3(0.5, -0.5, 0.0);  // full opposite torques: the platform tilts fast
  RobotState s = state_at_rest(Vec3::Constant(0.25));
  Fault fault = Fault::none;
  for (int k = 0; k < 40000 && fault == Fault::none; ++k) fault = integrate(model, s, in, 0.25e-3).fault;
  EXPECT_EQ(fault, Fault::out_of_workspace);
  EXPECT_EQ(integrate(model, s, in, 0.25e-3).limit, Reach::tilt) << "full opposite torques tilt the platform over";
  EXPECT_LE(forward_kinematics(model, s.position).tilt(), model.params().tilt_max);
}

TEST(Integrator, OneStepWithinToleranceAgreesWithFineStepsAndKeepsThePose) {
  const RobotModel model;
  const PlantInputs in = nominal_inputs(model);  // no torque: a smooth fall over 1 ms
  RobotState fine = tilted_moving_start();
  for (int k = 0; k < 64; ++k) ASSERT_EQ(integrate(model, fine, in, 1e-3 / 64).fault, Fault::none);
  RobotState s = tilted_moving_start();
  PositionTerms terms = position_terms(model, forward_kinematics(model, s.position), in);
  const StepTolerance tolerance{.position = 1e-9, .velocity = 1e-6};
  ASSERT_TRUE(integrate_within(model, s, terms, in, 1e-3, tolerance).has_value());
  EXPECT_LE((s.position - fine.position).lpNorm<Eigen::Infinity>(), tolerance.position);
  EXPECT_LE((s.velocity - fine.velocity).lpNorm<Eigen::Infinity>(), tolerance.velocity);
  EXPECT_DOUBLE_EQ(s.time, 1e-3);
  EXPECT_EQ(terms.pose.tool, forward_kinematics(model, s.position).tool);
  EXPECT_EQ(terms.mass, position_terms(model, forward_kinematics(model, s.position), in).mass);
}

TEST(Integrator, OneStepAboveToleranceChangesNothing) {
  const RobotModel model;
  const PlantInputs in = nominal_inputs(model);
  RobotState s = tilted_moving_start();
  const RobotState before = s;
  PositionTerms terms = position_terms(model, forward_kinematics(model, s.position), in);
  EXPECT_FALSE(integrate_within(model, s, terms, in, 1e-3, {.position = 0, .velocity = 0}).has_value());
  EXPECT_EQ(s.position, before.position);
  EXPECT_EQ(s.velocity, before.velocity);
  EXPECT_EQ(terms.pose.tool, forward_kinematics(model, before.position).tool);
}

TEST(Integrator, OneStepIntoAStopIsRefusedAtTheSimulationsTolerance) {
  const RobotModel model;
  const PlantInputs in = nominal_inputs(model);
  RobotState s = state_at_rest(Vec3::Constant(model.params().stroke_min + 5e-5));
  s.velocity = Vec3::Constant(-0.1);  // reaches the lower stops half-way through the step
  PositionTerms terms = position_terms(model, forward_kinematics(model, s.position), in);
  const RobotState before = s;
  EXPECT_FALSE(integrate_within(model, s, terms, in, 1e-3, {.position = 1e-12, .velocity = 1e-9}).has_value());
  EXPECT_EQ(s.position, before.position);
}

TEST(Integrator, NystromRk4IsFourthOrderWithVelocityDependentForces) {
  // Friction (viscous and Coulomb's tanh) and C·q̇ make q̈ depend on q̇: the case Nyström's form must
  // still integrate to fourth order. Over a fixed 8 ms, halving h divides the error by 2⁴.
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.friction.smoothing = 5.0;  // a band wide enough to be crossed smoothly at these steps
  in.motor_torque = Vec3(0.02, -0.01, 0.015);
  const auto run = [&](int steps) {
    RobotState s = tilted_moving_start();
    for (int k = 0; k < steps; ++k) EXPECT_EQ(integrate(model, s, in, 8e-3 / steps).fault, Fault::none);
    return s;
  };
  const RobotState exact = run(512);
  double last_error = 0.0;
  for (int steps : {4, 8, 16}) {
    const double error = (run(steps).position - exact.position).lpNorm<Eigen::Infinity>();
    if (last_error > 0.0) {
      EXPECT_NEAR(std::log2(last_error / error), 4.0, 0.3) << steps << " steps";
    }
    last_error = error;
  }
}

TEST(Integrator, EveryNonFiniteInputChannelIsRefused) {
  const RobotModel model;
  for (int channel = 0; channel < 10; ++channel) {
    PlantInputs in = nominal_inputs(model);
    const double bad = channel % 2 == 0 ? std::nan("") : std::numeric_limits<double>::infinity();
    switch (channel) {
      case 0: in.motor_torque[2] = bad; break;
      case 1: in.fault_factor[0] = bad; break;
      case 2: in.torque_disturbance[1] = bad; break;
      case 3: in.platform_force[0] = bad; break;
      case 4: in.platform_moment[2] = bad; break;
      case 5: in.tool_force[1] = bad; break;
      case 6: in.payload_mass = bad; break;
      case 7: in.friction.viscous = bad; break;
      case 8: in.friction.coulomb = bad; break;
      case 9: in.friction.smoothing = bad; break;
    }
    RobotState s = tilted_moving_start();
    EXPECT_EQ(integrate(model, s, in, 0.25e-3).fault, Fault::non_finite) << "channel " << channel;
    EXPECT_EQ(s.position, tilted_moving_start().position);
  }
}

TEST(Integrator, LargeFiniteInputsAreNotTakenForNonFinite) {
  // The finiteness test sums 0·x: finite numbers whose plain sum would overflow still pass it.
  // Health factors of 1e308 on zero torques change nothing and overflow nothing.
  const RobotModel model;
  PlantInputs in = nominal_inputs(model);
  in.fault_factor = Vec3::Constant(1e308);
  RobotState s = tilted_moving_start();
  RobotState reference = s;
  EXPECT_EQ(integrate(model, s, in, 0.25e-3).fault, Fault::none);
  EXPECT_EQ(integrate(model, reference, nominal_inputs(model), 0.25e-3).fault, Fault::none);
  EXPECT_EQ(s.position, reference.position);
}

TEST(Integrator, FrictionBandIsTwoSmoothingRatesAroundRest) {
  const RobotModel model;
  const MotorFriction friction = default_friction(model);
  const double edge = kFrictionBand * friction.smoothing / model.screw_ratio();  // ḋ [m/s]
  EXPECT_TRUE(in_friction_band(model, Vec3(0.1, 0.9 * edge, -0.1), friction));
  EXPECT_TRUE(in_friction_band(model, Vec3(0.1, 0.1, -0.9 * edge), friction));
  EXPECT_FALSE(in_friction_band(model, Vec3(1.1 * edge, -1.1 * edge, 0.1), friction));
  EXPECT_FALSE(in_friction_band(model, Vec3::Zero(), {friction.viscous, 0.0, friction.smoothing}))
      << "without Coulomb friction there is no band";
}

}  // namespace
}  // namespace psplab
