// Per-call cost of the robot model: FK, tool IK, dynamics terms, one RK4 step, and the parts a
// closed-loop period is made of (position terms, one velocity stage, the one-step period, the reference).
// Run: ./build/release/bench/psplab_bench --benchmark_filter='Forward|ToolIk|Dynamics|Rk4|Position|Period|Reference'
#include <benchmark/benchmark.h>

#include "engine/integrator.hpp"

namespace psplab {
namespace {

const RobotModel& model() {
  static const RobotModel m;
  return m;
}

/// A tilted pose and a small perturbation that varies per iteration (no constant folding).
Vec3 pose_d(std::size_t i) {
  const double w = 1e-4 * static_cast<double>(i % 64);
  return Vec3(0.25 + w, 0.27 - w, 0.22 + 0.5 * w);
}

void BM_ForwardKinematics(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(forward_kinematics(model(), pose_d(i++)));
}
BENCHMARK(BM_ForwardKinematics);

void BM_ToolIkNearStart(benchmark::State& state) {
  const Vec3 target = forward_kinematics(model(), pose_d(0)).tool;
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3 start = pose_d(0) + Vec3::Constant(1e-4 * static_cast<double>(1 + i++ % 8));
    benchmark::DoNotOptimize(tool_inverse_kinematics(model(), target, start));
  }
}
BENCHMARK(BM_ToolIkNearStart);

void BM_DynamicsTerms(benchmark::State& state) {
  const Vec3 dd(0.01, -0.02, 0.015);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_dynamics(model(), pose_d(i++), dd, 0.5).terms);
}
BENCHMARK(BM_DynamicsTerms);

void BM_ForwardDynamics(benchmark::State& state) {
  const Vec3 dd(0.01, -0.02, 0.015);
  PlantInputs in = nominal_inputs(model());
  in.motor_torque = Vec3::Constant(0.017);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(forward_dynamics(model(), pose_d(i++), dd, in));
}
BENCHMARK(BM_ForwardDynamics);

/// The position terms of one stage: forward kinematics, Jacobians, M factorised, gravity (3 a period).
void BM_PositionTerms(benchmark::State& state) {
  const PlantInputs in = nominal_inputs(model());
  PositionTerms at;
  std::size_t i = 0;
  for (auto _ : state) {
    position_terms(model(), pose_d(i++), in, at);
    benchmark::DoNotOptimize(at);
  }
}
BENCHMARK(BM_PositionTerms);

/// One velocity stage from position terms: C·q̇, drives with friction, stops, the solve (4 a period).
void BM_ForwardDynamicsFromTerms(benchmark::State& state) {
  PlantInputs in = nominal_inputs(model());
  in.motor_torque = Vec3::Constant(0.017);
  const PositionTerms at = position_terms(model(), forward_kinematics(model(), pose_d(0)), in);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3 dd(0.01 + 1e-4 * static_cast<double>(i++ % 64), -0.02, 0.015);
    benchmark::DoNotOptimize(forward_dynamics(model(), at, pose_d(0), dd, in));
  }
}
BENCHMARK(BM_ForwardDynamicsFromTerms);

/// A whole control period in one step with its error estimate (what a period outside the friction
/// band costs the plant): three positions, four velocity stages and the end state's.
void BM_OneStepPeriod(benchmark::State& state) {
  PlantInputs in = nominal_inputs(model());
  in.motor_torque = Vec3::Constant(0.0167);
  RobotState start = state_at_rest(pose_d(0));
  start.velocity = Vec3(0.01, -0.02, 0.015);  // outside the friction band
  const PositionTerms start_terms = position_terms(model(), forward_kinematics(model(), start.position), in);
  for (auto _ : state) {
    RobotState s = start;
    PositionTerms terms = start_terms;
    benchmark::DoNotOptimize(integrate_within(model(), s, terms, in, 1e-3, {.position = 1, .velocity = 1}));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_OneStepPeriod);

void BM_Rk4Step(benchmark::State& state) {
  PlantInputs in = nominal_inputs(model());
  in.motor_torque = Vec3::Constant(0.0167);
  RobotState s = state_at_rest(pose_d(0));
  for (auto _ : state) {
    integrate(model(), s, in, 0.25e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4Step);

}  // namespace
}  // namespace psplab
