#pragma once
// The changes a Simulation takes between steps (engine/simulation.hpp; simulation_changes.cpp checks,
// applies and describes them), the errors that refuse one, and the timeline's rule of when a
// scheduled change is due.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "engine/controller.hpp"
#include "engine/disturbance.hpp"
#include "engine/field_error.hpp"
#include "engine/trajectory.hpp"
#include "engine/types.hpp"

namespace psplab {

/// Peak speed [m/s] of the displacement part of a blend onto a distant new trajectory: a join across
/// Δ metres takes at least 1.875·Δ/kMaxJoinSpeed seconds (a minimum-jerk move of Δ in time T peaks
/// at 1.875·Δ/T); the two paths' own speeds add to it, weighted by the blend.
inline constexpr double kMaxJoinSpeed = 0.05;

/// Whether a change scheduled at `time` [s] is due at a step starting at `now` [s]: at the first step
/// whose time is ≥ `time`, within a billionth of the control period (step times are sums of periods,
/// so 0.3 s is reached at step 300 although 300·0.001 is 0.30000000000000004). The one rule of every
/// timeline: Simulation::schedule and the live session's scenario timeline.
inline bool is_due(double time, double now, double control_period) { return time <= now + 1e-9 * control_period; }

/// Thrown when a change or configuration cannot be applied; the simulation is unchanged.
class SimulationError : public FieldError {
 public:
  using FieldError::FieldError;
};

/// A change refused because the simulation holds as much of something as it may (e.g.
/// kMaxHeldDisturbances); the input itself is fine and would be accepted later.
class SimulationLimitError : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

/// Most disturbances a Simulation holds at once (pending or active; finished ones are dropped at
/// the step they end, removed ones at once). Keeps the step's cost bounded.
inline constexpr std::size_t kMaxHeldDisturbances = 256;

// --- the changes ---------------------------------------------------------------------------
/// Follow a new trajectory from now on (its t = 0 is now). With transition > 0 the reference is
/// blended from the current one onto it (Transition) over max(transition, 1.875·distance/kMaxJoinSpeed)
/// seconds, so that it never steps; transition = 0 jumps to the new trajectory's start at once.
struct SetTrajectory {
  std::shared_ptr<const Trajectory> trajectory;
  double transition = kDefaultRampIn;  ///< [s], in [0, 3600]
};
/// Fresh controllers of this kind on all joints.
struct SetController {
  std::string kind;
};
/// A controller parameter to `value`; joint −1: all three.
struct SetControllerParam {
  std::string name;
  double value;
  int joint = -1;
};
/// Every parameter of the current kind (torque_max aside) to its value under a preset of that kind;
/// joint −1: all three.
struct SetControllerPreset {
  std::string name;
  int joint = -1;
};
/// A warm start of each joint.
struct LoadRules {
  std::array<RuleSet, 3> rules;
};
/// A disturbance added; start < now means: from now.
struct AddDisturbance {
  Disturbance disturbance;
};
/// Ends the disturbance with this id now.
struct RemoveDisturbance {
  std::uint64_t id;
};
struct ClearDisturbances {};
/// m_t [kg], in [0, 20].
struct SetPayload {
  double mass;
};
/// b_m [N·m·s/rad], τ_c [N·m].
struct SetFriction {
  double viscous;
  double coulomb;
};
/// Each factor in [0, 1].
struct SetFault {
  Vec3 factor;
};
struct SetSensorNoise {
  SensorNoise noise;
};
using Change =
    std::variant<SetTrajectory, SetController, SetControllerParam, SetControllerPreset, LoadRules, AddDisturbance,
                 RemoveDisturbance, ClearDisturbances, SetPayload, SetFriction, SetFault, SetSensorNoise>;

/// A human-readable line for `change` ("param k1 = 40 on joint 0", "disturbance tool_force impulse
/// …"); a trajectory change names the blend it was joined over when `joined_over` > 0 [s].
std::string describe_change(const Change& change, double joined_over = 0);

/// A change and when it took effect (a recorder beside the step keeps these; the step keeps none).
struct ChangeRecord {
  std::int64_t step;  ///< index of the first step that ran with the change
  double time;        ///< simulated time of that step [s]
  std::string what;   ///< human-readable description
  bool operator==(const ChangeRecord&) const = default;
};

}  // namespace psplab
