// The step and its stages (engine/simulation.hpp): construction, reset, and the two halves of the
// step, between which the caller measures the controller's compute time (the engine reads no clock).
#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/simulation_checks.hpp"

namespace psplab {

using simulation_checks::require_compute_time;
using simulation_checks::require_reachable;
using simulation_checks::validate_config;

Simulation::Simulation(std::shared_ptr<const RobotModel> model, const SimulationConfig& config,
                       std::shared_ptr<const Trajectory> trajectory, const std::string& controller_kind)
    : model_(std::move(model)),
      config_(config),
      requested_(std::move(trajectory)),
      trajectory_(requested_),
      references_(*model_),
      nominal_(nominal_conditions(*model_)),
      conditions_(nominal_),
      noise_(config.noise_seed) {
  validate_config(config_);
  require_reachable(*model_, trajectory_.get());
  for (auto& c : controllers_) {
    c = make_controller(controller_kind);
    c->set_param("torque_max", model_->params().torque_max);
  }
  disturbances_.reserve(kMaxHeldDisturbances);
  place_at_trajectory_start();
}

void Simulation::place_at_trajectory_start() {
  trajectory_ = requested_;
  const Vec3 start = trajectory_->sample(0.0).position;
  const ToolIkResult ik = tool_inverse_kinematics(*model_, start, Vec3::Constant(model_->params().home));
  state_ = state_at_rest(ik.d);  // reachable: checked with the trajectory
  terms_ = position_terms(*model_, ik.pose, plant_inputs(state_.time));
  references_.seed(ik.d);
  trajectory_origin_ = 0.0;
}

void Simulation::reset() {
  place_at_trajectory_start();
  for (auto& c : controllers_) c->reset();
  conditions_ = nominal_;
  disturbances_.clear();
  next_disturbance_id_ = 1;
  noise_.reseed(config_.noise_seed);
  command_.setZero();
  fault_.reset();
  fault_limit_ = Reach::ok;
  steps_ = 0;
  last_compute_time_ = 0;
  mid_step_ = false;
  sample_ = {};
  events_.clear();
  changes_.clear();
  disturbance_events_.clear();
}

void Simulation::require_between_steps(const char* call) const {
  if (mid_step_)
    throw std::logic_error(std::string("Simulation::") + call + " between step_control() and step_plant()");
}

// --- the step --------------------------------------------------------------------------------

bool Simulation::step(double compute_time) {
  require_compute_time(compute_time, "compute_time");  // before anything: a refused step does nothing
  return step_control() && step_plant(compute_time);
}

bool Simulation::step_control() {
  if (fault_) return false;
  require_between_steps("step_control()");
  changes_.clear();
  disturbance_events_.clear();
  apply_due_changes();
  events_.clear();
  const Measurement measured = sense();
  if (!control(measured, reference())) {  // the last good state and sample stay
    fault_ = Fault::non_finite;
    fault_limit_ = Reach::ok;
    return false;
  }
  mid_step_ = true;
  return true;
}

bool Simulation::step_plant(double compute_time) {
  if (fault_) return false;
  if (!mid_step_) throw std::logic_error("Simulation::step_plant() without step_control() before it");
  require_compute_time(compute_time, "compute_time");
  mid_step_ = false;
  last_compute_time_ = compute_time;
  sample_.compute_time = compute_time;
  record(references_.last());
  follow_disturbances(state_.time);
  const StepReport report = integrate_period();
  sample_.at_stop = report.at_stop;
  if (report.fault != Fault::none) {
    fault_ = report.fault;
    fault_limit_ = report.limit;
    return false;
  }
  ++steps_;  // terms_ are the new state's: the integration kept them
  return true;
}

void Simulation::set_last_compute_time(double seconds) {
  require_compute_time(seconds, "last_compute_time");
  last_compute_time_ = seconds;
  sample_.compute_time = seconds;
}

// --- its stages ------------------------------------------------------------------------------

void Simulation::apply_due_changes() {
  std::size_t due = 0;
  while (due < timeline_.size() && is_due(timeline_[due].first, state_.time, config_.control_period)) ++due;
  for (std::size_t i = 0; i < due; ++i) {
    try {
      apply(timeline_[i].second);
      changes_.push_back({steps_, state_.time, describe(timeline_[i].second)});
    } catch (const std::invalid_argument& e) {  // a scheduled change is validated only now
      changes_.push_back({steps_, state_.time, std::string("refused: ") + e.what()});
    }
  }
  timeline_.erase(timeline_.begin(), timeline_.begin() + static_cast<std::ptrdiff_t>(due));
}
Simulation::Measurement Simulation::sense() {
  Measurement m{motor_angles(*model_, state_.position), motor_angles(*model_, state_.velocity)};
  const SensorNoise& n = conditions_.noise;
  if (n.angle_std > 0 || n.rate_std > 0)
    for (int i = 0; i < 3; ++i) {
      m.angle[i] += n.angle_std * noise_.next();
      m.rate[i] += n.rate_std * noise_.next();
    }
  return m;
}

const JointReference& Simulation::reference() {
  return references_.update(trajectory_->sample(state_.time - trajectory_origin_));
}

bool Simulation::control(const Measurement& measured, const JointReference& ref) {
  int total_rules = 0;
  for (const auto& c : controllers_) total_rules += static_cast<int>(c->rules().size());
  const double loop_time = config_.loop_timing == LoopTiming::modelled
                               ? config_.loop_time_base + config_.loop_time_per_rule * total_rules
                               : last_compute_time_;
  std::array<ControlOutput, 3> out;
  for (int j = 0; j < 3; ++j) {
    const JointSignals in{ref.angle[j],      ref.rate[j],      ref.angular_acceleration[j],
                          measured.angle[j], measured.rate[j], config_.control_period,
                          loop_time};
    out[j] = controllers_[j]->update(in);
    for (const ControllerEvent& e : controllers_[j]->events()) events_.push_back({state_.time, j, e});
  }
  // A gain at the edge of its range (h → 0, say) can overflow a law: no such number leaves the step.
  for (const ControlOutput& o : out)
    if (!std::isfinite(o.torque) || !std::isfinite(o.u_fnn) || !std::isfinite(o.u_smc) || !std::isfinite(o.s))
      return false;
  sample_.loop_time = loop_time;
  for (int j = 0; j < 3; ++j) {
    command_[j] = saturate_torque(*model_, out[j].torque);  // the drive's own limit
    sample_.torque[j] = command_[j];
    sample_.u_fnn[j] = out[j].u_fnn;
    sample_.u_smc[j] = out[j].u_smc;
    sample_.surface[j] = out[j].s;
    sample_.saturated[j] = out[j].saturated || command_[j] != out[j].torque;
    sample_.rules[j] = static_cast<int>(controllers_[j]->rules().size());
  }
  return true;
}

PlantInputs Simulation::plant_inputs(double t) const {
  PlantInputs in;
  in.motor_torque = command_;
  in.fault_factor = conditions_.fault_factor;
  in.payload_mass = conditions_.payload_mass;
  in.friction = conditions_.friction;
  for (const Disturbance& d : disturbances_) {
    const double f = d.factor(t);
    if (f == 0.0) continue;
    switch (d.channel) {
      case DisturbanceChannel::platform_wrench:
        in.platform_force += f * d.force;
        in.platform_moment += f * d.moment;
        break;
      case DisturbanceChannel::tool_force: in.tool_force += f * d.force; break;
      case DisturbanceChannel::motor_torque: in.torque_disturbance += f * d.force; break;
    }
  }
  return in;
}

std::uint32_t Simulation::disturbance_flags(double t) const {
  std::uint32_t flags = 0;
  for (const Disturbance& d : disturbances_)
    if (d.active(t)) flags |= 1u << static_cast<int>(d.channel);
  if (conditions_.payload_mass != nominal_.payload_mass) flags |= kFlagPayload;
  if (conditions_.friction.viscous != nominal_.friction.viscous ||
      conditions_.friction.coulomb != nominal_.friction.coulomb)
    flags |= kFlagFriction;
  if (conditions_.fault_factor.minCoeff() < 1.0) flags |= kFlagFault;
  if (conditions_.noise.angle_std > 0 || conditions_.noise.rate_std > 0) flags |= kFlagNoise;
  return flags;
}

void Simulation::follow_disturbances(double t) {
  for (Disturbance& d : disturbances_)
    if (!d.started && d.active(t)) {
      d.started = true;
      disturbance_events_.push_back({d.id, true});
    }
  std::erase_if(disturbances_, [&](const Disturbance& d) {
    const bool finished = !(t < d.start + d.duration);
    if (finished && d.started) disturbance_events_.push_back({d.id, false});
    return finished;
  });
}

bool Simulation::inputs_held(const PlantInputs& in) const {
  if (disturbances_.empty()) return true;  // only disturbance profiles change inside a period
  const double h = config_.control_period / config_.substeps;
  double t = state_.time;
  for (int k = 1; k < config_.substeps; ++k) {
    t += h;
    const PlantInputs later = plant_inputs(t);
    if (later.platform_force != in.platform_force || later.platform_moment != in.platform_moment ||
        later.tool_force != in.tool_force || later.torque_disturbance != in.torque_disturbance)
      return false;
  }
  return true;
}

StepReport Simulation::integrate_period() {
  const double end = static_cast<double>(steps_ + 1) * config_.control_period;  // no drift from summing h
  const PlantInputs first = plant_inputs(state_.time);
  if (config_.one_step && config_.integrator == Integrator::rk4 && config_.substeps > 1 && inputs_held(first) &&
      !in_friction_band(*model_, state_.velocity, first.friction))
    if (const auto one = integrate_within(*model_, state_, terms_, first, config_.control_period, kPeriodTolerance)) {
      state_.time = end;
      return *one;
    }
  const RobotState start = state_;  // a refused one-step changed neither
  const PositionTerms start_terms = terms_;
  const double h = config_.control_period / config_.substeps;
  StepReport total;
  for (int k = 0; k < config_.substeps; ++k) {
    const PlantInputs in = k == 0 ? first : plant_inputs(state_.time);
    const StepReport r = integrate(*model_, state_, terms_, in, h, config_.integrator);
    for (int i = 0; i < 3; ++i) total.at_stop[i] = total.at_stop[i] || r.at_stop[i];
    if (r.fault != Fault::none) {
      state_ = start;
      terms_ = start_terms;
      total.fault = r.fault;
      total.limit = r.limit;
      return total;
    }
  }
  state_.time = end;
  return total;
}

void Simulation::record(const JointReference& ref) {
  sample_.step = steps_;
  sample_.time = state_.time;
  sample_.tool_desired = ref.tool.position;
  sample_.tool_actual = terms_.pose.tool;
  sample_.tool_error = (ref.tool.position - terms_.pose.tool).norm();
  sample_.angle_desired = ref.angle;
  sample_.angle_actual = motor_angles(*model_, state_.position);
  sample_.angle_error = ref.angle - sample_.angle_actual;
  sample_.rate_error = ref.rate - motor_angles(*model_, state_.velocity);
  sample_.disturbances = disturbance_flags(state_.time);
}

}  // namespace psplab
