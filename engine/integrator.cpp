#include "engine/integrator.hpp"

#include <cmath>

namespace psplab {
namespace {

/// True when every number of the step is finite: 0·x is 0 for a finite x and NaN otherwise, so one
/// sum of them tells (cheaper than a test per number, on every step; no sum of large x can overflow).
bool finite_step(const RobotState& state, const PlantInputs& in, double h) {
  const auto zeros = [](const Vec3& v) { return (0.0 * v).sum(); };
  const double sum = zeros(in.motor_torque) + zeros(in.fault_factor) + zeros(in.torque_disturbance) +
                     zeros(in.platform_force) + zeros(in.platform_moment) + zeros(in.tool_force) +
                     zeros(state.position) + zeros(state.velocity) + 0.0 * in.payload_mass + 0.0 * in.friction.viscous +
                     0.0 * in.friction.coulomb + 0.0 * in.friction.smoothing + 0.0 * h;
  return sum == 0.0;
}

/// A step of the fourth-order Runge–Kutta–Nyström method and its last stage's slopes (v₄, a₄), which
/// the error estimate needs.
struct NystromStep {
  RobotState next;
  Vec3 v4, a4;
};

/// RK4 in Nyström's form for q̈ = f(q, q̇) (Kreyszig, Advanced Engineering Mathematics, §21.3):
/// RK4's velocity stages and weights, but stages 2 and 3 evaluated at one position,
/// q + h/2·q̇ + h²/8·a₁ (the mean of RK4's two), and stage 4 at q + h·q̇ + h²/2·a₃. The new state
/// is RK4's: q + h·q̇ + h²/6·(a₁ + a₂ + a₃), q̇ + h/6·(a₁ + 2a₂ + 2a₃ + a₄). Still fourth order, with
/// three positions a step instead of four; `start` holds the position terms at s.position, `stage`
/// is a buffer for the stages'.
NystromStep nystrom(const RobotModel& model, const RobotState& s, const PositionTerms& start, const PlantInputs& in,
                    double h, PositionTerms& stage) {
  const Vec3& q = s.position;
  const Vec3& v = s.velocity;
  const Vec3 a1 = forward_dynamics(model, start, q, v, in);
  PositionTerms& at = stage;  // the middle position's terms, then stage 4's
  const Vec3 q_mid = q + 0.5 * h * v + (h * h / 8.0) * a1;
  position_terms(model, q_mid, in, at);
  const Vec3 a2 = forward_dynamics(model, at, q_mid, v + 0.5 * h * a1, in);
  const Vec3 v3 = v + 0.5 * h * a2;
  const Vec3 a3 = forward_dynamics(model, at, q_mid, v3, in);
  const Vec3 q4 = q + h * v + (h * h / 2.0) * a3;
  const Vec3 v4 = v + h * a3;
  position_terms(model, q4, in, at);
  const Vec3 a4 = forward_dynamics(model, at, q4, v4, in);
  NystromStep step{{}, v4, a4};
  step.next.position = q + h * v + (h * h / 6.0) * (a1 + a2 + a3);
  step.next.velocity = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  step.next.time = s.time + h;
  return step;
}

RobotState semi_implicit_euler(const RobotModel& model, const RobotState& s, const PositionTerms& start,
                               const PlantInputs& in, double h) {
  RobotState next;
  next.velocity = s.velocity + h * forward_dynamics(model, start, s.position, s.velocity, in);
  next.position = s.position + h * next.velocity;
  next.time = s.time + h;
  return next;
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
  PositionTerms terms = position_terms(model, forward_kinematics(model, state.position), in);
  return integrate(model, state, terms, in, h, method);
}

StepReport integrate(const RobotModel& model, RobotState& state, PositionTerms& terms, const PlantInputs& in, double h,
                     Integrator method) {
  StepReport report;
  if (!finite_step(state, in, h)) {
    report.fault = Fault::non_finite;
    return report;
  }
  if (!terms.hold_for(in)) terms = position_terms(model, terms.pose, in);
  PositionTerms end;
  const RobotState next = method == Integrator::rk4 ? nystrom(model, state, terms, in, h, end).next
                                                    : semi_implicit_euler(model, state, terms, in, h);
  if (!next.position.allFinite() || !next.velocity.allFinite()) {
    report.fault = Fault::non_finite;
    return report;
  }
  position_terms(model, next.position, in, end);
  report = check_step(model, next, end.pose);
  if (report.fault == Fault::none) {
    state = next;
    terms = end;
  }
  return report;
}

bool in_friction_band(const RobotModel& model, const Vec3& dd, const MotorFriction& friction) {
  if (friction.coulomb == 0.0) return false;
  const double band = kFrictionBand * friction.smoothing / model.screw_ratio();  // in ḋ [m/s]
  return (dd.array().abs() < band).any();
}

std::optional<StepReport> integrate_within(const RobotModel& model, RobotState& state, PositionTerms& terms,
                                           const PlantInputs& in, double h, const StepTolerance& tolerance) {
  if (!finite_step(state, in, h)) return std::nullopt;
  if (!terms.hold_for(in)) terms = position_terms(model, terms.pose, in);
  PositionTerms end;
  const NystromStep step = nystrom(model, state, terms, in, h, end);
  const RobotState& next = step.next;
  if (!next.position.allFinite() || !next.velocity.allFinite()) return std::nullopt;
  position_terms(model, next.position, in, end);
  const StepReport report = check_step(model, next, end.pose);
  if (report.fault != Fault::none) return std::nullopt;
  remember_velocity_product(model, end, next.velocity);  // the next step's first stage, too
  const Vec3 a5 = forward_dynamics(model, end, next.position, next.velocity, in);
  const double position_error = (h / 6.0) * (step.v4 - next.velocity).lpNorm<Eigen::Infinity>();
  const double velocity_error = (h / 6.0) * (step.a4 - a5).lpNorm<Eigen::Infinity>();
  if (!(position_error <= tolerance.position && velocity_error <= tolerance.velocity)) return std::nullopt;
  state = next;
  terms = end;
  return report;
}

}  // namespace psplab
