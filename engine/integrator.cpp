#include "engine/integrator.hpp"

#include <cmath>

namespace psplab {
namespace {

bool finite(const PlantInputs& in) {
  return in.motor_torque.allFinite() && in.fault_factor.allFinite() && in.torque_disturbance.allFinite() &&
         in.platform_force.allFinite() && in.platform_moment.allFinite() && in.tool_force.allFinite() &&
         std::isfinite(in.payload_mass) && std::isfinite(in.friction.viscous) && std::isfinite(in.friction.coulomb) &&
         std::isfinite(in.friction.smoothing);
}

/// An RK4 step and its last stage's slopes (v₄, a₄), which the error estimate needs.
struct Rk4Step {
  RobotState next;
  Vec3 v4, a4;
};

Rk4Step rk4(const RobotModel& model, const RobotState& s, const PlatformPose& pose, const PlantInputs& in, double h) {
  const Vec3 a1 = forward_dynamics(model, pose, s.position, s.velocity, in);
  const Vec3 v1 = s.velocity;
  const Vec3 v2 = s.velocity + 0.5 * h * a1;
  const Vec3 a2 = forward_dynamics(model, s.position + 0.5 * h * v1, v2, in);
  const Vec3 v3 = s.velocity + 0.5 * h * a2;
  const Vec3 a3 = forward_dynamics(model, s.position + 0.5 * h * v2, v3, in);
  const Vec3 v4 = s.velocity + h * a3;
  const Vec3 a4 = forward_dynamics(model, s.position + h * v3, v4, in);
  Rk4Step step{{}, v4, a4};
  step.next.position = s.position + (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
  step.next.velocity = s.velocity + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  step.next.time = s.time + h;
  return step;
}

RobotState semi_implicit_euler(const RobotModel& model, const RobotState& s, const PlatformPose& pose,
                               const PlantInputs& in, double h) {
  RobotState next;
  next.velocity = s.velocity + h * forward_dynamics(model, pose, s.position, s.velocity, in);
  next.position = s.position + h * next.velocity;
  next.time = s.time + h;
  return next;
}

bool finite_step(const RobotState& state, const PlantInputs& in, double h) {
  return finite(in) && state.position.allFinite() && state.velocity.allFinite() && std::isfinite(h);
}

/// Stops and workspace limits at the new state `next`, whose pose is `pose`.
StepReport check_step(const RobotModel& model, const RobotState& next, const PlatformPose& pose) {
  StepReport report;
  const RobotParams& p = model.params();
  for (int i = 0; i < 3; ++i) {
    const double d = next.position[i];
    report.at_stop[i] = d > p.stroke_max || d < p.stroke_min;
    if (d > p.stroke_max + kStopPenetrationLimit || d < p.stroke_min - kStopPenetrationLimit)
      report.limit = Reach::stroke;
    else if (!(pose.slide[i] >= p.slide_min && pose.slide[i] <= p.arm_length) && report.limit == Reach::ok)
      report.limit = Reach::slide;
  }
  if (!(pose.normal.z() >= model.cos_tilt_max()) && report.limit == Reach::ok) report.limit = Reach::tilt;  // θ ≤ θ_max
  if (report.limit != Reach::ok) report.fault = Fault::out_of_workspace;
  return report;
}

}  // namespace

RobotState state_at_rest(const Vec3& d) { return RobotState{d, Vec3::Zero(), 0.0}; }

const char* to_string(Fault f) {
  switch (f) {
    case Fault::none: return "none";
    case Fault::non_finite: return "non-finite state or input";
    case Fault::out_of_workspace: return "state left the workspace";
    case Fault::internal_error: return "internal error (the server log has the details)";
  }
  return "unknown";
}

std::string fault_text(Fault fault, Reach limit) {
  std::string text = to_string(fault);
  if (limit != Reach::ok) text += std::string(": ") + to_string(limit);
  return text;
}

StepReport integrate(const RobotModel& model, RobotState& state, const PlantInputs& in, double h, Integrator method) {
  PlatformPose pose = forward_kinematics(model, state.position);
  return integrate(model, state, pose, in, h, method);
}

StepReport integrate(const RobotModel& model, RobotState& state, PlatformPose& pose, const PlantInputs& in, double h,
                     Integrator method) {
  StepReport report;
  if (!finite_step(state, in, h)) {
    report.fault = Fault::non_finite;
    return report;
  }
  const RobotState next =
      method == Integrator::rk4 ? rk4(model, state, pose, in, h).next : semi_implicit_euler(model, state, pose, in, h);
  if (!next.position.allFinite() || !next.velocity.allFinite()) {
    report.fault = Fault::non_finite;
    return report;
  }
  PlatformPose next_pose = forward_kinematics(model, next.position);
  report = check_step(model, next, next_pose);
  if (report.fault == Fault::none) {
    state = next;
    pose = next_pose;
  }
  return report;
}

std::optional<StepReport> integrate_within(const RobotModel& model, RobotState& state, PlatformPose& pose,
                                           const PlantInputs& in, double h, const StepTolerance& tolerance) {
  if (!finite_step(state, in, h)) return std::nullopt;
  const Rk4Step step = rk4(model, state, pose, in, h);
  const RobotState& next = step.next;
  if (!next.position.allFinite() || !next.velocity.allFinite()) return std::nullopt;
  PlatformPose next_pose = forward_kinematics(model, next.position);
  const Vec3 a5 = forward_dynamics(model, next_pose, next.position, next.velocity, in);
  const double position_error = (h / 6.0) * (step.v4 - next.velocity).lpNorm<Eigen::Infinity>();
  const double velocity_error = (h / 6.0) * (step.a4 - a5).lpNorm<Eigen::Infinity>();
  if (!(position_error <= tolerance.position && velocity_error <= tolerance.velocity)) return std::nullopt;
  const StepReport report = check_step(model, next, next_pose);
  if (report.fault != Fault::none) return std::nullopt;
  state = next;
  pose = next_pose;
  return report;
}

}  // namespace psplab
