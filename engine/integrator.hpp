#pragma once
// Fixed-step time integration of the robot's rigid-body state (docs/model.md §6).
#include <array>
#include <optional>
#include <string>

#include "engine/dynamics.hpp"
#include "engine/kinematics.hpp"

namespace psplab {

/// Mutable mechanical state of the robot (the model lives apart, in RobotModel).
struct RobotState {
  Vec3 position = Vec3::Zero();  ///< d [m]: actuator positions (spherical-joint heights).
  Vec3 velocity = Vec3::Zero();  ///< ḋ [m/s].
  double time = 0;               ///< simulated time [s].
};

/// A robot at rest at actuator positions d [m].
RobotState state_at_rest(const Vec3& d);

enum class Integrator {
  rk4,                  ///< 4th-order Runge–Kutta in Nyström's form for q̈ = f(q, q̇) (default)
  semi_implicit_euler,  ///< symplectic Euler: v += a·h, then q += v·h (cheap)
};

/// Why a step was refused; the state is left as it was before the step.
enum class Fault {
  none,
  non_finite,        ///< a NaN/inf appeared in the state or the inputs
  out_of_workspace,  ///< tilt or slide limit exceeded, or a stroke stop penetrated too deep
  internal_error,    ///< the software around the step failed (Simulation::stop_on_internal_error)
};
const char* to_string(Fault f);
/// "state left the workspace: platform tilt limit exceeded", or the fault alone when `limit` is ok.
std::string fault_text(Fault fault, Reach limit);

/// What happened during one integration step.
struct StepReport {
  Fault fault = Fault::none;
  Reach limit = Reach::ok;        ///< with out_of_workspace: which limit (stroke = stop broken through).
  std::array<bool, 3> at_stop{};  ///< actuator i was beyond its stroke (a hard-stop contact).
};

/// Penetration beyond a stroke end [m] after which the stop is taken as broken (a fault).
inline constexpr double kStopPenetrationLimit = 0.01;

/// Advances `state` by h [s] under constant inputs (zero-order hold). On a fault the state is
/// unchanged and the report says why.
StepReport integrate(const RobotModel& model, RobotState& state, const PlantInputs& in, double h,
                     Integrator method = Integrator::rk4);
/// The same from `terms`, the position terms at state.position (recomputed first unless they hold for
/// `in`), which it keeps so: the new state's terms serve the workspace check and the next step.
StepReport integrate(const RobotModel& model, RobotState& state, PositionTerms& terms, const PlantInputs& in, double h,
                     Integrator method = Integrator::rk4);

/// Bounds on the local error estimate of one RK4 step (integrate_within).
struct StepTolerance {
  double position;  ///< [m] on d.
  double velocity;  ///< [m/s] on ḋ.
};

/// Half-width of Coulomb friction's band, in ω_c: a motor rate within 2·ω_c of zero puts a period
/// where τ_c·tanh(ω/ω_c) bends sharply. One step of a period that starts there is outside
/// kPeriodTolerance (circle-dgfnc, 5000 periods: 272 of the 279 that start in the band, and of the
/// others 79 of 4721), so the simulation goes to the substeps without trying it.
inline constexpr double kFrictionBand = 2.0;

/// True when some motor rate κ·ḋ_i [rad/s] is within kFrictionBand·ω_c of zero and τ_c ≠ 0.
bool in_friction_band(const RobotModel& model, const Vec3& dd, const MotorFriction& friction);

/// One RK4 step of h [s], kept only when its error estimate is within `tolerance` and the new
/// state is finite and inside the workspace; otherwise nothing changes and it returns nullopt.
/// The estimate is the gap to the embedded third-order solution that weights the slopes of the
/// stages and of the end state (k₅, one more evaluation) by (1/6, 1/3, 1/3, 0, 1/6):
/// h/6·(k₄ − k₅). `terms` as in integrate().
std::optional<StepReport> integrate_within(const RobotModel& model, RobotState& state, PositionTerms& terms,
                                           const PlantInputs& in, double h, const StepTolerance& tolerance);

}  // namespace psplab
