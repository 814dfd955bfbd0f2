#pragma once
// The closed loop (docs/model.md §5–6): robot state, trajectory, three joint controllers, disturbances
// and time in one object; the model is shared and never changes, everything else is the object's.
// step() advances one control period in named stages, in two halves:
//   step_control(): apply_due_changes → sense → reference → control (the one point where the
//                   controllers write the motor command);
//   step_plant():   record → disturbances → integrate (RK4, command held: zero-order hold).
// The engine reads no clock: the caller measures the controller's compute time (the run time of
// step_control(), which the live loop times) or takes it from a recording, and hands it to the step;
// LoopTiming::measured gives it to the next step's C_t as Δt. Given the same configuration, seed,
// change timeline and compute times, two runs are bit-identical (with the default modelled loop
// time, whatever the compute times).
// The changes a simulation takes between steps are in simulation_changes.hpp. The code:
// simulation.cpp (the step and its stages), simulation_changes.cpp (check, apply, describe,
// schedule), simulation_checkpoint.cpp (checkpoint and restore, validated).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "engine/cloning_ptr.hpp"
#include "engine/controller.hpp"
#include "engine/disturbance.hpp"
#include "engine/integrator.hpp"
#include "engine/joint_reference.hpp"
#include "engine/simulation_changes.hpp"

namespace psplab {

/// How Δt, the control-loop run time in DGFNC's C_t, is obtained.
enum class LoopTiming {
  modelled,  ///< base + per_rule·(rules of all joints): deterministic (default, headless runs)
  measured,  ///< the compute time the caller gave the previous step (the live server: step_control()'s run time)
};

/// Timing and numerics of a run (docs/model.md §6 defaults).
struct SimulationConfig {
  double control_period = 1e-3;  ///< [s], controller rate 1 kHz.
  int substeps = 4;              ///< RK4 substeps of a period whose one-step error is above kPeriodTolerance.
  bool one_step = true;          ///< try each RK4 period as one step first (false: always `substeps`).
  Integrator integrator = Integrator::rk4;
  LoopTiming loop_timing = LoopTiming::modelled;
  double loop_time_base = 2e-6;        ///< modelled Δt at R = 0 [s].
  double loop_time_per_rule = 0.1e-6;  ///< modelled Δt per rule of all joints [s].
  std::uint64_t noise_seed = 1;        ///< seed of the sensor noise.
};

/// Error bounds under which a period's RK4 integration is one step of the whole period instead of
/// `substeps` (docs/model.md §3): its estimated error stays at that of the 4 substeps (circle-dgfnc:
/// the tool within 1.9 pm of 16 fixed substeps over 8 s, as 4 fixed substeps are).
inline constexpr StepTolerance kPeriodTolerance{.position = 1e-12, .velocity = 1e-9};

/// Bits of Sample::disturbances.
enum DisturbanceFlag : std::uint32_t {
  kFlagPlatformWrench = 1u << 0,
  kFlagToolForce = 1u << 1,
  kFlagMotorTorque = 1u << 2,
  kFlagPayload = 1u << 3,   ///< payload differs from the model's nominal
  kFlagFriction = 1u << 4,  ///< friction differs from the model's nominal
  kFlagFault = 1u << 5,     ///< some fault factor below 1
  kFlagNoise = 1u << 6,     ///< sensor noise on
};

/// What one step recorded, at the step's start time t (state at t, command issued at t).
struct Sample {
  std::int64_t step = 0;
  double time = 0;                    ///< t [s]
  Vec3 tool_desired = Vec3::Zero();   ///< [m], {B}
  Vec3 tool_actual = Vec3::Zero();    ///< [m], {B} (true state, no noise)
  double tool_error = 0;              ///< |desired − actual| [m]
  Vec3 angle_desired = Vec3::Zero();  ///< Θ_ref [rad]
  Vec3 angle_actual = Vec3::Zero();   ///< Θ [rad], true
  Vec3 angle_error = Vec3::Zero();    ///< Θ_ref − Θ [rad], true
  Vec3 rate_error = Vec3::Zero();     ///< Θ̇_ref − Θ̇ [rad/s], true
  Vec3 torque = Vec3::Zero();         ///< commanded, saturated [N·m]
  Vec3 u_fnn = Vec3::Zero();          ///< FNN part [N·m]
  Vec3 u_smc = Vec3::Zero();          ///< supervisory / linear part [N·m]
  Vec3 surface = Vec3::Zero();        ///< s [rad/s]
  std::array<int, 3> rules{};         ///< R per joint
  std::array<bool, 3> saturated{};    ///< command clipped at ±τ_max
  std::array<bool, 3> at_stop{};      ///< actuator on a stroke hard stop during the step
  std::uint32_t disturbances = 0;     ///< DisturbanceFlag bits active at t
  double loop_time = 0;               ///< Δt given to C_t this step [s]
  double compute_time = 0;            ///< the compute time the caller gave this step [s] (0: not timed)
};

/// A disturbance of the simulation starting (first step it is active) or ending (first step after
/// its last active one; a removal is no event).
struct DisturbanceEvent {
  std::uint64_t id = 0;
  bool started = false;  ///< true: started; false: ended
  bool operator==(const DisturbanceEvent&) const = default;
};

/// A controller event with the joint and time it happened.
struct SimulationEvent {
  double time;  ///< simulated time of the step [s]
  int joint;    ///< 0, 1 or 2
  ControllerEvent event;
  bool operator==(const SimulationEvent&) const = default;
};

/// Everything a Simulation holds besides its model, as plain data: what checkpoint() gives and the
/// restoring constructor takes. A simulation restored from it steps bit for bit as the original
/// would (as a copy does), and its checkpoint() equals this one. Times are simulated seconds,
/// positions in the base frame {B}, joint quantities in actuator or motor-angle space per joint.
/// Not held, because they follow from what is: the platform pose (forward kinematics of
/// state.position) and the nominal conditions (the model's).
struct SimulationCheckpoint {
  RobotParams robot;        ///< the parameters of the model it ran on (restoring checks the model has them)
  SimulationConfig config;  ///< timing, numerics, noise seed
  /// The trajectory last requested (construction or SetTrajectory): where reset() starts. Never null.
  std::shared_ptr<const Trajectory> requested_trajectory;
  /// What the reference follows: requested_trajectory, or a Transition onto it (a blend in progress,
  /// possibly from an earlier blend). Never null.
  std::shared_ptr<const Trajectory> trajectory;
  double trajectory_origin = 0;  ///< simulated time [s] at which `trajectory`'s t = 0 is, in [0, state.time]
  std::array<ControllerState, 3> controllers;  ///< each joint's controller: kind, parameters, rules, integral
  /// The reference generator's last output: its position d_ref [m] is the next IK's start, and the
  /// whole of it is held if that IK fails.
  JointReference reference;
  bool reference_ok = true;               ///< false once the generator has held a reference because IK failed
  RobotState state;                       ///< d [m], ḋ [m/s], t [s]; t = steps · control_period
  PlantConditions conditions;             ///< payload, friction, fault factors and sensor noise now
  std::vector<Disturbance> disturbances;  ///< held (pending or active), in order of id, with their ids
  std::uint64_t next_disturbance_id = 1;  ///< the id of the next AddDisturbance, above every held one
  GaussianNoiseState noise;               ///< the sensor-noise generator where it is in its sequence
  /// Scheduled changes not yet applied: (time [s], change), sorted by time (stable: equal times in
  /// the order they were scheduled).
  std::vector<std::pair<double, Change>> timeline;
  Vec3 command = Vec3::Zero();          ///< motor torques [N·m] held over the period (ZOH), the last step's
  Sample sample;                        ///< the last step's (a fault keeps the last good one)
  std::vector<SimulationEvent> events;  ///< controller events of the last step
  std::vector<ChangeRecord> changes;    ///< scheduled changes the last step applied or refused
  std::vector<DisturbanceEvent> disturbance_events;  ///< disturbances the last step started or ended
  std::optional<Fault> fault;                        ///< what stopped the run; none while it runs
  Reach fault_limit = Reach::ok;                     ///< the workspace limit, with Fault::out_of_workspace only
  std::int64_t steps = 0;                            ///< steps taken since the start or the last reset
  /// The compute time [s] the caller gave the last step (step_plant(), set_last_compute_time()): with
  /// LoopTiming::measured the next step's Δt in C_t.
  double last_compute_time = 0;
};

/// The closed-loop simulation. The model is shared and immutable; everything else is owned.
class Simulation {
 public:
  /// Starts at rest at the trajectory's start point with `controller_kind` on all joints.
  /// Throws SimulationError if the trajectory is unreachable or the configuration invalid.
  Simulation(std::shared_ptr<const RobotModel> model, const SimulationConfig& config,
             std::shared_ptr<const Trajectory> trajectory, const std::string& controller_kind = "dgfnc");
  /// Continues from `checkpoint` (of checkpoint(), possibly after a trip through storage) on `model`,
  /// which must have checkpoint.robot's parameters: stepping gives the samples the checkpointed
  /// simulation would have given, bit for bit. Validates everything first and throws SimulationError
  /// naming the field ("robot", "state.time", "controllers[1].params.k1", "disturbances[0].duration",
  /// "timeline[2].time" …) and the limit or the inconsistency.
  Simulation(std::shared_ptr<const RobotModel> model, const SimulationCheckpoint& checkpoint);
  /// An independent copy: same model (shared), state, controllers (cloned), disturbances, timeline
  /// and log; stepping both gives bit-identical samples.
  Simulation(const Simulation& other) = default;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) = default;
  Simulation& operator=(Simulation&&) = default;

  /// Applies a change now: it takes effect at the next step. Validates first and throws
  /// SimulationError (SimulationLimitError at a capacity, or the controller's ParamError) leaving
  /// everything as it was. Keeps no record: describe() gives its text. Between steps only: throws
  /// std::logic_error between step_control() and step_plant().
  void apply(const Change& change);
  /// Throws what apply() would throw for `change` now, changing nothing.
  void check(const Change& change) const;
  /// A human-readable line for `change` as applied now (call it right after apply(): a trajectory
  /// change names the blend the simulation chose).
  std::string describe(const Change& change) const;
  /// The duration [s] of the blend onto the current trajectory (0 when it was not blended in).
  double blend_duration() const;
  /// Queues a change for the first step whose time is ≥ `time` (validated when it is applied;
  /// use apply() for immediate validation).
  void schedule(double time, Change change);

  /// The complete mutable state, as complete as a copy (see SimulationCheckpoint). Between steps
  /// only: throws std::logic_error between step_control() and step_plant().
  SimulationCheckpoint checkpoint() const;

  /// Advances one control period: step_control(), then step_plant(compute_time). `compute_time` [s]
  /// is this step's as the caller knows it (a recorded run's; 0 when it is not timed: modelled loop
  /// timing needs none). Returns false when the step faults, and does nothing once a fault has
  /// stopped the run. Throws SimulationError (field "compute_time"), doing nothing, unless
  /// compute_time is finite and ≥ 0.
  bool step(double compute_time = 0);
  /// The step's first half, for a caller that times the controller: applies the scheduled changes
  /// due, senses, takes the reference and runs the controllers, which write the motor command (with
  /// LoopTiming::measured, C_t's Δt is the compute time the last step was given). The caller times
  /// this call and hands the time to step_plant(). Returns false, doing nothing more, once a fault
  /// has stopped the run or when a controller's output is not finite (that faults the run: the
  /// state and sample stay the last good ones). Throws std::logic_error if step_plant() is due.
  bool step_control();
  /// The step's second half: records the sample, follows the disturbances and integrates the
  /// period under the command. `compute_time` [s] is step_control()'s run time as the caller measured
  /// it (or a recorded run's): the sample reports it, and LoopTiming::measured gives it to the next
  /// step's C_t as Δt. Returns false when the integration faults (the state stays the last good one)
  /// or the run is stopped. Throws SimulationError (field "compute_time") unless finite and ≥ 0,
  /// and std::logic_error unless step_control() ran since the last step.
  bool step_plant(double compute_time);

  /// Replaces the compute time [s] the last step was given (its sample's, and the next step's Δt
  /// under LoopTiming::measured). A replay of a recorded live run, which times its own steps, sets
  /// after each step the time that run measured, so that it steps on bit for bit. Throws
  /// SimulationError (field "last_compute_time") unless finite and ≥ 0.
  void set_last_compute_time(double seconds);

  /// Stops the run as a fault would (Fault::internal_error), keeping the last good state: for the
  /// code around the step when something it did not foresee went wrong. reset() clears it.
  void stop_on_internal_error() {
    if (!fault_) fault_ = Fault::internal_error;
    fault_limit_ = Reach::ok;
    mid_step_ = false;
  }

  /// Back to the start: robot at rest at the trajectory's start, t = 0, controllers reset to their
  /// initial (or warm-start) state, disturbances cleared, conditions nominal. Parameters are kept.
  void reset();

  const Sample& last_sample() const { return sample_; }
  const std::vector<SimulationEvent>& last_events() const { return events_; }
  /// The scheduled changes the last step() applied (or refused, "refused: …"), with their text.
  const std::vector<ChangeRecord>& last_changes() const { return changes_; }
  /// The disturbances that started or ended at the last step().
  const std::vector<DisturbanceEvent>& last_disturbance_events() const { return disturbance_events_; }
  std::optional<Fault> fault() const { return fault_; }
  /// Which workspace limit stopped the run (Reach::ok unless fault() is out_of_workspace).
  Reach fault_limit() const { return fault_limit_; }
  /// What stopped the run, e.g. "state left the workspace: platform tilt limit exceeded"; "" without a fault.
  std::string fault_text() const { return fault_ ? psplab::fault_text(*fault_, fault_limit_) : std::string(); }

  const RobotModel& model() const { return *model_; }
  const SimulationConfig& config() const { return config_; }
  const RobotState& state() const { return state_; }
  const PlatformPose& pose() const { return terms_.pose; }
  /// What the reference follows now: the requested trajectory, or a Transition onto it.
  const Trajectory& trajectory() const { return *trajectory_; }
  /// The trajectory last requested (at construction or by SetTrajectory), where reset() starts.
  const Trajectory& requested_trajectory() const { return *requested_; }
  const JointController& controller(int joint) const { return *controllers_[joint]; }
  const PlantConditions& conditions() const { return conditions_; }
  /// The held disturbances (pending or active), in order of their ids.
  const std::vector<Disturbance>& disturbances() const { return disturbances_; }
  double time() const { return state_.time; }
  std::int64_t steps() const { return steps_; }
  /// The id the next AddDisturbance gets (ids count up from 1 since the start or reset).
  std::uint64_t next_disturbance_id() const { return next_disturbance_id_; }

 private:
  struct Measurement {
    Vec3 angle, rate;
  };

  void apply_validated(const Change& change);
  /// Throws std::logic_error naming `call` between step_control() and step_plant().
  void require_between_steps(const char* call) const;
  void apply_due_changes();
  /// Marks disturbances that start at sample time `t`, drops the ones finished by `t`, and reports both.
  void follow_disturbances(double t);
  Measurement sense();
  const JointReference& reference();
  /// The controllers' stage: writes command_ and the sample's control fields. False, writing
  /// nothing, when a controller's output is not finite (the step faults, the state stays).
  bool control(const Measurement& measured, const JointReference& ref);
  StepReport integrate_period();
  /// True when every substep of the period would see the inputs `in` of its start.
  bool inputs_held(const PlantInputs& in) const;
  void record(const JointReference& ref);
  PlantInputs plant_inputs(double t) const;
  std::uint32_t disturbance_flags(double t) const;
  void place_at_trajectory_start();
  /// The trajectory the reference follows after `change`: a Transition onto it unless transition = 0.
  std::shared_ptr<const Trajectory> joined(const SetTrajectory& change) const;

  std::shared_ptr<const RobotModel> model_;
  SimulationConfig config_;
  std::shared_ptr<const Trajectory> requested_;
  std::shared_ptr<const Trajectory> trajectory_;
  double trajectory_origin_ = 0;                            ///< simulated time at which the trajectory's t = 0 is
  std::array<CloningPtr<JointController>, 3> controllers_;  ///< copied by cloning
  ReferenceGenerator references_;
  RobotState state_;
  PositionTerms terms_;      ///< the dynamics' position terms at state_ (its pose among them), kept by the integration
  PlantConditions nominal_;  ///< the model's nominal conditions (flags compare against them)
  PlantConditions conditions_;
  std::vector<Disturbance> disturbances_;  ///< held: pending or active, in order of id, at most kMaxHeldDisturbances
  std::uint64_t next_disturbance_id_ = 1;  ///< id of the next AddDisturbance
  GaussianNoise noise_;
  std::vector<std::pair<double, Change>> timeline_;   ///< pending, sorted by time (stable)
  std::vector<ChangeRecord> changes_;                 ///< scheduled changes of the last step
  std::vector<DisturbanceEvent> disturbance_events_;  ///< of the last step
  std::vector<SimulationEvent> events_;
  Vec3 command_ = Vec3::Zero();  ///< the motor torques held during the period (ZOH)
  Sample sample_;
  std::optional<Fault> fault_;
  Reach fault_limit_ = Reach::ok;
  std::int64_t steps_ = 0;
  double last_compute_time_ = 0;  ///< the compute time given to the last step [s]
  bool mid_step_ = false;         ///< step_control() ran: step_plant() is due
};

}  // namespace psplab
