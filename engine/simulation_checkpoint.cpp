// A simulation's checkpoint (engine/simulation.hpp, SimulationCheckpoint): taking it, and the
// restoring constructor, which validates every field before the simulation steps on.
#include <cmath>

#include "engine/simulation.hpp"
#include "engine/simulation_checks.hpp"

namespace psplab {
namespace {

using simulation_checks::in_range;
using simulation_checks::require;
using simulation_checks::require_compute_time;
using simulation_checks::require_reachable;
using simulation_checks::validate_config;
using simulation_checks::validate_disturbance;

/// "name[index]", a field of one element of a list.
std::string element(std::string_view name, std::size_t index) {
  return std::string(name) + "[" + std::to_string(index) + "]";
}

/// Runs `check`, naming its SimulationError's field under `parent` ("conditions" + "payload").
template <class Check>
void within(const std::string& parent, const Check& check) {
  try {
    check();
  } catch (const SimulationError& e) {
    throw SimulationError(parent + "." + e.field(), e.reason());
  }
}

bool all_finite(const JointReference& r) {
  return r.tool.position.allFinite() && r.tool.velocity.allFinite() && r.tool.acceleration.allFinite() &&
         r.position.allFinite() && r.velocity.allFinite() && r.acceleration.allFinite() && r.angle.allFinite() &&
         r.rate.allFinite() && r.angular_acceleration.allFinite();
}

}  // namespace

Simulation::Simulation(std::shared_ptr<const RobotModel> model, const SimulationCheckpoint& c)
    : model_(std::move(model)),
      config_(c.config),
      requested_(c.requested_trajectory),
      trajectory_(c.trajectory),
      trajectory_origin_(c.trajectory_origin),
      references_(*model_),
      state_(c.state),
      nominal_(nominal_conditions(*model_)),
      conditions_(c.conditions),
      next_disturbance_id_(c.next_disturbance_id),
      noise_(c.noise),
      timeline_(c.timeline),
      changes_(c.changes),
      disturbance_events_(c.disturbance_events),
      events_(c.events),
      command_(c.command),
      sample_(c.sample),
      fault_(c.fault),
      fault_limit_(c.fault_limit),
      steps_(c.steps),
      last_compute_time_(c.last_compute_time) {
  require(model_->params() == c.robot, "robot", "differs from the parameters of the model to restore on");
  validate_config(config_);
  require_reachable(*model_, requested_.get(), "requested_trajectory");
  if (trajectory_ != requested_) require_reachable(*model_, trajectory_.get(), "trajectory");
  require(steps_ >= 0, "steps", "must be >= 0");
  // Step times are whole periods (integrate_period), so a checkpoint's time and step count agree.
  require(state_.time == static_cast<double>(steps_) * config_.control_period, "state.time",
          "must be steps · control_period");
  require(state_.position.allFinite(), "state.position", "must be finite");
  require(state_.velocity.allFinite(), "state.velocity", "must be finite");
  require(in_range(trajectory_origin_, 0.0, state_.time), "trajectory_origin", "must be in [0, state.time] s");
  for (std::size_t j = 0; j < controllers_.size(); ++j) {
    try {
      controllers_[j] = make_controller(c.controllers[j]);
    } catch (const ParamError& e) {
      throw SimulationError(element("controllers", j) + "." + e.field(), e.reason());
    }
  }
  require(all_finite(c.reference), "reference", "must be finite");
  references_.restore(c.reference, c.reference_ok);
  within("conditions", [&] {
    check(SetPayload{conditions_.payload_mass});
    check(SetFriction{conditions_.friction.viscous, conditions_.friction.coulomb});
    require(conditions_.friction.smoothing == nominal_.friction.smoothing, "friction.smoothing",
            "must be the model's coulomb_smoothing (no change sets it)");
    check(SetFault{conditions_.fault_factor});
    check(SetSensorNoise{conditions_.noise});
  });
  require(c.disturbances.size() <= kMaxHeldDisturbances, "disturbances",
          "at most " + std::to_string(kMaxHeldDisturbances) + " held at once");
  std::uint64_t last_id = 0;
  for (std::size_t i = 0; i < c.disturbances.size(); ++i) {
    const Disturbance& d = c.disturbances[i];
    validate_disturbance(d, element("disturbances", i));
    require(d.id > last_id, element("disturbances", i), "id", "must be above the previous disturbance's");
    last_id = d.id;
  }
  require(next_disturbance_id_ > last_id, "next_disturbance_id", "must be above every held disturbance's id");
  disturbances_.reserve(kMaxHeldDisturbances);
  disturbances_.assign(c.disturbances.begin(), c.disturbances.end());
  for (std::size_t i = 0; i < timeline_.size(); ++i)
    require(!std::isnan(timeline_[i].first) && (i == 0 || timeline_[i - 1].first <= timeline_[i].first),
            element("timeline", i), "time", "must be a number, not before the time of the entry ahead of it");
  require(command_.allFinite(), "command", "must be finite");
  for (std::size_t i = 0; i < events_.size(); ++i)
    require(events_[i].joint >= 0 && events_[i].joint <= 2, element("events", i), "joint", "must be 0, 1 or 2");
  require(fault_limit_ == Reach::ok || fault_ == Fault::out_of_workspace, "fault_limit",
          "must be ok unless the fault is out_of_workspace");
  require_compute_time(last_compute_time_, "last_compute_time");
  terms_ = position_terms(*model_, forward_kinematics(*model_, state_.position), plant_inputs(state_.time));
}

SimulationCheckpoint Simulation::checkpoint() const {
  require_between_steps("checkpoint()");  // half a step is no state to continue from
  std::array<ControllerState, 3> controllers;
  for (std::size_t j = 0; j < controllers.size(); ++j) controllers[j] = controllers_[j]->state();
  return {.robot = model_->params(),
          .config = config_,
          .requested_trajectory = requested_,
          .trajectory = trajectory_,
          .trajectory_origin = trajectory_origin_,
          .controllers = std::move(controllers),
          .reference = references_.last(),
          .reference_ok = references_.ok(),
          .state = state_,
          .conditions = conditions_,
          .disturbances = disturbances_,
          .next_disturbance_id = next_disturbance_id_,
          .noise = noise_.state(),
          .timeline = timeline_,
          .command = command_,
          .sample = sample_,
          .events = events_,
          .changes = changes_,
          .disturbance_events = disturbance_events_,
          .fault = fault_,
          .fault_limit = fault_limit_,
          .steps = steps_,
          .last_compute_time = last_compute_time_};
}

}  // namespace psplab
