// How a Simulation checks, applies, describes and schedules the changes of simulation_changes.hpp
// (a change is validated whole before anything of it is applied), and describe_change().
#include "engine/simulation_changes.hpp"

#include <algorithm>
#include <sstream>

#include "engine/overloaded.hpp"
#include "engine/simulation.hpp"
#include "engine/simulation_checks.hpp"
#include "engine/trajectory_blend.hpp"

namespace psplab {
namespace {

using simulation_checks::in_range;
using simulation_checks::require;
using simulation_checks::require_reachable;
using simulation_checks::validate_disturbance;

std::string vec_text(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

}  // namespace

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
                 [&](const SetFriction& c) { os << "friction viscous " << c.viscous << ", coulomb " << c.coulomb; },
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
  require_between_steps("apply()");
  check(change);
  apply_validated(change);
}

void Simulation::schedule(double time, Change change) {
  const auto pos = std::upper_bound(timeline_.begin(), timeline_.end(), time,
                                    [](double t, const auto& entry) { return t < entry.first; });
  timeline_.insert(pos, {time, std::move(change)});
}

}  // namespace psplab
