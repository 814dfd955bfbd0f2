#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "engine/overloaded.hpp"
#include "engine/trajectory_blend.hpp"

namespace psplab {
namespace {


/// Throws SimulationError(field, message) unless `ok` (builds no string when ok: checks run on the loop).
void require(bool ok, std::string_view field, std::string_view message) {
  if (!ok) throw SimulationError(std::string(field), std::string(message));
}

/// require() of the member `member` of `parent` ("disturbances[2]" + "start").
void require(bool ok, std::string_view parent, std::string_view member, std::string_view message) {
  if (!ok) throw SimulationError(std::string(parent) + "." + std::string(member), std::string(message));
}

bool in_range(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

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

/// A disturbance's own numbers (`field` names it: "disturbance", "disturbances[2]").
void validate_disturbance(const Disturbance& d, std::string_view field) {
  require(std::isfinite(d.start), field, "start", "must be finite");
  require(d.duration > 0 && !std::isnan(d.duration), field, "duration", "must be > 0 s");
  require(d.force.allFinite() && d.moment.allFinite(), field, "force", "must be finite");
  require(d.profile != DisturbanceProfile::sine || in_range(d.frequency, 1e-3, 500.0), field, "frequency",
          "must be in [0.001, 500] Hz");
}

void validate_config(const SimulationConfig& c) {
  require(in_range(c.control_period, 1e-4, 0.1), "control_period", "must be in [0.0001, 0.1] s");
  require(c.substeps >= 1 && c.substeps <= 100, "substeps", "must be an integer in [1, 100]");
  require(in_range(c.loop_time_base, 0.0, 1.0), "loop_time_base", "must be in [0, 1] s");
  require(in_range(c.loop_time_per_rule, 0.0, 1.0), "loop_time_per_rule", "must be in [0, 1] s");
}

void require_reachable(const RobotModel& model, const Trajectory* trajectory, std::string_view field = "trajectory") {
  require(trajectory != nullptr, field, "is missing");
  if (const auto bad = find_unreachable(model, *trajectory)) {
    std::ostringstream os;
    os << "leaves the workspace at t = " << bad->time << " s, tool point (" << bad->point.x() << ", "
       << bad->point.y() << ", " << bad->point.z() << ") m: " << to_string(bad->reason);
    throw SimulationError(std::string(field), os.str());
  }
}

bool all_finite(const JointReference& r) {
  return r.tool.position.allFinite() && r.tool.velocity.allFinite() && r.tool.acceleration.allFinite() &&
         r.position.allFinite() && r.velocity.allFinite() && r.acceleration.allFinite() && r.angle.allFinite() &&
         r.rate.allFinite() && r.angular_acceleration.allFinite();
}

std::string vec_text(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

}  // namespace

Simulation::Simulation(std::shared_ptr<const RobotModel> model, const SimulationConfig& config,
                       std::shared_ptr<const Trajectory> trajectory, const std::string& controller_kind)
    : model_(std::move(model)), config_(config), requested_(std::move(trajectory)), trajectory_(requested_),
      references_(*model_), nominal_(nominal_conditions(*model_)), conditions_(nominal_), noise_(config.noise_seed) {
  validate_config(config_);
  require_reachable(*model_, trajectory_.get());
  for (auto& c : controllers_) {
    c = make_controller(controller_kind);
    c->set_param("torque_max", model_->params().torque_max);
  }
  disturbances_.reserve(kMaxHeldDisturbances);
  place_at_trajectory_start();
}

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
  require(std::isfinite(last_compute_time_) && last_compute_time_ >= 0, "last_compute_time", "must be a time >= 0 s");
  pose_ = forward_kinematics(*model_, state_.position);
}

SimulationCheckpoint Simulation::checkpoint() const {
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

void Simulation::place_at_trajectory_start() {
  trajectory_ = requested_;
  const Vec3 start = trajectory_->sample(0.0).position;
  const ToolIkResult ik = tool_inverse_kinematics(*model_, start, Vec3::Constant(model_->params().home));
  state_ = state_at_rest(ik.d);  // reachable: checked with the trajectory
  pose_ = forward_kinematics(*model_, state_.position);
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
  sample_ = {};
  events_.clear();
  changes_.clear();
  disturbance_events_.clear();
}

std::shared_ptr<const Trajectory> Simulation::joined(const SetTrajectory& c) const {
  require(c.trajectory != nullptr, "trajectory", "is missing");
  require(in_range(c.transition, 0.0, 3600.0), "trajectory.ramp_in", "must be in [0, 3600] s");
  if (c.transition == 0.0) return c.trajectory;
  double elapsed = state_.time - trajectory_origin_;
  std::shared_ptr<const Trajectory> from = trajectory_;
  // A finished blend is just its target: continue from that, so that nesting stays shallow.
  while (const auto* t = dynamic_cast<const Transition*>(from.get())) {
    if (elapsed < t->duration()) break;
    from = t->to();
  }
  const double distance = (c.trajectory->sample(0.0).position - from->sample(elapsed).position).norm();
  const double duration = std::max(c.transition, 1.875 * distance / kMaxJoinSpeed);
  try {
    return std::make_shared<const Transition>(from, elapsed, c.trajectory, duration);
  } catch (const TrajectoryError& e) {
    throw SimulationError("trajectory", e.reason());
  }
}

void Simulation::check(const Change& change) const {
  std::visit(Overloaded{
                 [&](const SetTrajectory& c) { require_reachable(*model_, joined(c).get()); },
                 [&](const SetController& c) { make_controller(c.kind); },
                 [&](const SetControllerParam& c) {
                   require(c.joint >= -1 && c.joint <= 2, "joint", "must be -1 (all) or 0..2");
                   for (int j = 0; j < 3; ++j)
                     if (c.joint < 0 || c.joint == j) controllers_[j]->validate_param(c.name, c.value);
                 },
                 [&](const SetControllerPreset& c) {
                   require(c.joint >= -1 && c.joint <= 2, "joint", "must be -1 (all) or 0..2");
                   for (int j = 0; j < 3; ++j) {
                     if (c.joint >= 0 && c.joint != j) continue;
                     const auto probe = controllers_[j]->clone();
                     for (const auto& [name, value] : preset_values(probe->kind(), c.name))
                       probe->set_param(name, value);
                   }
                 },
                 [&](const LoadRules& c) {
                   for (int j = 0; j < 3; ++j) controllers_[j]->clone()->load_rules(c.rules[j]);
                 },
                 [&](const AddDisturbance& c) {
                   validate_disturbance(c.disturbance, "disturbance");
                   if (disturbances_.size() >= kMaxHeldDisturbances)
                     throw SimulationLimitError("disturbance", "at most " + std::to_string(kMaxHeldDisturbances) +
                                                                   " disturbances at once (pending or active); "
                                                                   "remove one or wait for one to end");
                 },
                 [&](const RemoveDisturbance& c) {
                   const bool known = std::any_of(disturbances_.begin(), disturbances_.end(),
                                                  [&](const Disturbance& d) { return d.id == c.id; });
                   if (!known)
                     throw SimulationError("id", "no pending or active disturbance with id " + std::to_string(c.id));
                 },
                 [&](const ClearDisturbances&) {},
                 [&](const SetPayload& c) { require(in_range(c.mass, 0.0, 20.0), "payload", "must be in [0, 20] kg"); },
                 [&](const SetFriction& c) {
                   require(in_range(c.viscous, 0.0, 1.0), "friction.viscous", "must be in [0, 1] N·m·s/rad");
                   require(in_range(c.coulomb, 0.0, 1.0), "friction.coulomb", "must be in [0, 1] N·m");
                 },
                 [&](const SetFault& c) {
                   for (int i = 0; i < 3; ++i)
                     require(in_range(c.factor[i], 0.0, 1.0), "fault", "each factor must be in [0, 1]");
                 },
                 [&](const SetSensorNoise& c) {
                   require(in_range(c.noise.angle_std, 0.0, 10.0), "noise.angle_std", "must be in [0, 10] rad");
                   require(in_range(c.noise.rate_std, 0.0, 1000.0), "noise.rate_std", "must be in [0, 1000] rad/s");
                 },
             },
             change);
}

void Simulation::apply_validated(const Change& change) {
  std::visit(Overloaded{
                 [&](const SetTrajectory& c) {
                   trajectory_ = joined(c);
                   requested_ = c.trajectory;
                   trajectory_origin_ = state_.time;
                 },
                 [&](const SetController& c) {
                   for (auto& ctl : controllers_) {
                     ctl = make_controller(c.kind);
                     ctl->set_param("torque_max", model_->params().torque_max);
                   }
                 },
                 [&](const SetControllerParam& c) {
                   for (int j = 0; j < 3; ++j)
                     if (c.joint < 0 || c.joint == j) controllers_[j]->set_param(c.name, c.value);
                 },
                 [&](const SetControllerPreset& c) {
                   for (int j = 0; j < 3; ++j) {
                     if (c.joint >= 0 && c.joint != j) continue;
                     for (const auto& [name, value] : preset_values(controllers_[j]->kind(), c.name))
                       controllers_[j]->set_param(name, value);
                   }
                 },
                 [&](const LoadRules& c) {
                   for (int j = 0; j < 3; ++j) controllers_[j]->load_rules(c.rules[j]);
                 },
                 [&](const AddDisturbance& c) {
                   Disturbance d = c.disturbance;
                   disturbances_.reserve(kMaxHeldDisturbances);  // a no-op unless this is a copy's first
                   d.start = std::max(d.start, state_.time);
                   d.id = next_disturbance_id_++;
                   d.started = false;
                   disturbances_.push_back(d);
                 },
                 [&](const RemoveDisturbance& c) {
                   std::erase_if(disturbances_, [&](const Disturbance& d) { return d.id == c.id; });
                 },
                 [&](const ClearDisturbances&) { disturbances_.clear(); },
                 [&](const SetPayload& c) { conditions_.payload_mass = c.mass; },
                 [&](const SetFriction& c) {
                   conditions_.friction.viscous = c.viscous;
                   conditions_.friction.coulomb = c.coulomb;
                 },
                 [&](const SetFault& c) { conditions_.fault_factor = c.factor; },
                 [&](const SetSensorNoise& c) { conditions_.noise = c.noise; },
             },
             change);
}

std::string describe_change(const Change& change, double joined_over) {
  std::ostringstream os;
  std::visit(Overloaded{
                 [&](const SetTrajectory& c) {
                   os << "trajectory " << c.trajectory->kind();
                   if (joined_over > 0) os << ", joined over " << joined_over << " s";
                 },
                 [&](const SetController& c) { os << "controller " << c.kind; },
                 [&](const SetControllerParam& c) {
                   os << "param " << c.name << " = " << c.value
                      << (c.joint < 0 ? "" : " on joint " + std::to_string(c.joint));
                 },
                 [&](const SetControllerPreset& c) {
                   os << "preset " << c.name << (c.joint < 0 ? "" : " on joint " + std::to_string(c.joint));
                 },
                 [&](const LoadRules& c) {
                   os << "warm start with " << c.rules[0].rules.size() << "/" << c.rules[1].rules.size() << "/"
                      << c.rules[2].rules.size() << " rules";
                 },
                 [&](const AddDisturbance& c) {
                   const Disturbance& d = c.disturbance;
                   os << "disturbance " << to_string(d.channel) << " " << to_string(d.profile) << " "
                      << vec_text(d.force) << " for " << d.duration << " s";
                 },
                 [&](const RemoveDisturbance& c) { os << "disturbance " << c.id << " removed"; },
                 [&](const ClearDisturbances&) { os << "disturbances cleared"; },
                 [&](const SetPayload& c) { os << "payload " << c.mass << " kg"; },
                 [&](const SetFriction& c) {
                   os << "friction viscous " << c.viscous << ", coulomb " << c.coulomb;
                 },
                 [&](const SetFault& c) { os << "fault factor " << vec_text(c.factor); },
                 [&](const SetSensorNoise& c) {
                   os << "sensor noise angle " << c.noise.angle_std << " rad, rate " << c.noise.rate_std << " rad/s";
                 },
             },
             change);
  return os.str();
}

std::string Simulation::describe(const Change& change) const {
  return describe_change(change, std::holds_alternative<SetTrajectory>(change) ? blend_duration() : 0.0);
}

double Simulation::blend_duration() const {
  const auto* t = dynamic_cast<const Transition*>(trajectory_.get());
  return t ? t->duration() : 0.0;
}

void Simulation::apply(const Change& change) {
  check(change);
  apply_validated(change);
}

void Simulation::schedule(double time, Change change) {
  const auto pos = std::upper_bound(timeline_.begin(), timeline_.end(), time,
                                    [](double t, const auto& entry) { return t < entry.first; });
  timeline_.insert(pos, {time, std::move(change)});
}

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
    const JointSignals in{ref.angle[j], ref.rate[j], ref.angular_acceleration[j], measured.angle[j],
                          measured.rate[j], config_.control_period, loop_time};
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

StepReport Simulation::integrate_period() {
  const RobotState start = state_;
  const double h = config_.control_period / config_.substeps;
  StepReport total;
  for (int k = 0; k < config_.substeps; ++k) {
    const StepReport r = integrate(*model_, state_, plant_inputs(state_.time), h, config_.integrator);
    for (int i = 0; i < 3; ++i) total.at_stop[i] = total.at_stop[i] || r.at_stop[i];
    if (r.fault != Fault::none) {
      state_ = start;
      total.fault = r.fault;
      total.limit = r.limit;
      return total;
    }
  }
  state_.time = static_cast<double>(steps_ + 1) * config_.control_period;  // no drift from summing h
  return total;
}

void Simulation::record(const JointReference& ref) {
  sample_.step = steps_;
  sample_.time = state_.time;
  sample_.tool_desired = ref.tool.position;
  sample_.tool_actual = pose_.tool;
  sample_.tool_error = (ref.tool.position - pose_.tool).norm();
  sample_.angle_desired = ref.angle;
  sample_.angle_actual = motor_angles(*model_, state_.position);
  sample_.angle_error = ref.angle - sample_.angle_actual;
  sample_.rate_error = ref.rate - motor_angles(*model_, state_.velocity);
  sample_.disturbances = disturbance_flags(state_.time);
}

void Simulation::set_last_compute_time(double seconds) {
  require(std::isfinite(seconds) && seconds >= 0, "last_compute_time", "must be a time >= 0 s");
  last_compute_time_ = seconds;
}

bool Simulation::step() {
  if (fault_) return false;
  changes_.clear();
  disturbance_events_.clear();
  apply_due_changes();
  events_.clear();
  const auto begin = std::chrono::steady_clock::now();
  const Measurement measured = sense();
  const JointReference& ref = reference();
  if (!control(measured, ref)) {  // the last good state and sample stay
    fault_ = Fault::non_finite;
    fault_limit_ = Reach::ok;
    return false;
  }
  last_compute_time_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  sample_.compute_time = last_compute_time_;
  record(ref);
  follow_disturbances(state_.time);
  const StepReport report = integrate_period();
  sample_.at_stop = report.at_stop;
  if (report.fault != Fault::none) {
    fault_ = report.fault;
    fault_limit_ = report.limit;
    return false;
  }
  ++steps_;
  pose_ = forward_kinematics(*model_, state_.position);
  return true;
}

}  // namespace psplab
