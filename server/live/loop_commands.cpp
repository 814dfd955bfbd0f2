// LoopCore's command application (loop_core.hpp): every command applies at a step boundary on
// the simulation thread, fills its reply and sends it with its event.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/overloaded.hpp"
#include "server/io/json_input.hpp"
#include "server/live/loop_core.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_past.hpp"

namespace psplab::live {
namespace {

bool is_controller_change(const Change& c) {
  return std::holds_alternative<SetController>(c) || std::holds_alternative<SetControllerParam>(c) ||
         std::holds_alternative<SetControllerPreset>(c) || std::holds_alternative<LoadRules>(c);
}

/// Where in the request a field the engine refused was: a controller parameter at "params.NAME" (or
/// "value") of its action's value, another field "<action>.<field>" as the engine names it.
std::string action_field(const Action& action, const FieldError& e) {
  if (dynamic_cast<const ParamError*>(&e) && (action.key == "controller" || action.key == "controller_param"))
    return join_path(action.path, action.key == "controller" ? "params." + e.field() : "value");
  if (e.field().empty()) return action.key;
  return e.field().rfind(action.key, 0) == 0 ? e.field() : action.key + "." + e.field();
}

/// Refusal of a change the engine or a controller turned down, naming the field of the request.
Reply refused_change(const Action& action, const std::invalid_argument& e) {
  if (const auto* f = dynamic_cast<const FieldError*>(&e))
    return refusal(dynamic_cast<const SimulationLimitError*>(&e) ? ErrorCode::conflict : ErrorCode::invalid,
                   action_field(action, *f), f->reason());
  return refusal(ErrorCode::invalid, action.key, e.what());
}

}  // namespace

Reply LoopCore::apply_actions(const ApplyActions& a, PendingCommand& p) {
  Robot* target = find(a.robot);
  if (!target) return refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(a.robot));
  const auto& held = main().disturbances();
  std::size_t added = 0, changes = 0;
  for (const Action& action : a.actions)
    for (const Change& c : action.changes) {
      ++changes;
      if (std::holds_alternative<AddDisturbance>(c)) ++added;
      if (std::holds_alternative<ClearDisturbances>(c)) added = 0;  // clearing makes room
      if (const auto* rm = std::get_if<RemoveDisturbance>(&c);
          rm && std::none_of(held.begin(), held.end(), [&](const Disturbance& d) { return d.id == rm->id; }))
        return refusal(ErrorCode::not_found, action.key,
                       "no pending or active disturbance with id " + std::to_string(rm->id));
    }
  if (added > 0 && held.size() + added > kMaxHeldDisturbances)
    return refusal(ErrorCode::conflict, "disturbance",
                   "at most " + std::to_string(kMaxHeldDisturbances) + " disturbances at once (pending or active), " +
                       std::to_string(held.size()) + " held now; remove one or wait for one to end");
  const std::uint64_t first_new_id = main().next_disturbance_id();
  const auto for_each_robot = [&](const Change& c, auto&& f) {
    if (is_controller_change(c)) return f(*target->sim);
    for (auto& r : robots_)  // a faulted ghost steps no more: it takes no further changes
      if (r->sim && (r.get() == target || !r->sim->fault())) f(*r->sim);
  };
  // Changes that depend on nothing else of the command (a gain, a condition, a new disturbance)
  // are checked on every robot they reach and then applied in place, with no copy; a trajectory's
  // reach check and blend, a kind or preset and the gains after it, a warm start or a removal go the
  // copies' way below.
  const auto independent = [](const Change& c) {
    return std::holds_alternative<SetControllerParam>(c) || std::holds_alternative<AddDisturbance>(c) ||
           std::holds_alternative<SetPayload>(c) || std::holds_alternative<SetFriction>(c) ||
           std::holds_alternative<SetFault>(c) || std::holds_alternative<SetSensorNoise>(c);
  };
  const bool in_place = std::all_of(a.actions.begin(), a.actions.end(), [&](const Action& action) {
    return std::all_of(action.changes.begin(), action.changes.end(), independent);
  });
  if (in_place && changes > 0) {
    for (const Action& action : a.actions) {
      try {
        for (const Change& c : action.changes) for_each_robot(c, [&](const Simulation& sim) { sim.check(c); });
      } catch (const std::invalid_argument& e) {
        return refused_change(action, e);
      }
    }
    for (const Action& action : a.actions)
      for (const Change& c : action.changes) for_each_robot(c, [&](Simulation& sim) { sim.apply(c); });
  } else if (changes > 0) {
    // Several changes may depend on each other (a kind, then its gains): apply them to copies
    // first, so that a refusal on any robot leaves every robot as it was. A copy holds no history,
    // so its cost is bounded whatever the session's length.
    std::vector<std::pair<Robot*, Simulation>> copies;
    copies.reserve(robots_.size());
    for (auto& r : robots_)
      if (r->sim && (r.get() == target || !r->sim->fault())) copies.emplace_back(r.get(), *r->sim);
    Simulation* target_copy = nullptr;
    for (auto& [r, sim] : copies)
      if (r == target) target_copy = &sim;
    for (const Action& action : a.actions) {
      try {
        for (const Change& c : action.changes) {
          if (is_controller_change(c)) {
            target_copy->apply(c);
          } else {
            for (auto& [r, sim] : copies) sim.apply(c);
          }
          if (std::holds_alternative<SetTrajectory>(c)) p.joined_over = target_copy->blend_duration();
        }
      } catch (const std::invalid_argument& e) {
        return refused_change(action, e);
      }
    }
    for (auto& [r, sim] : copies) r->sim = std::move(sim);
  }
  p.first_disturbance_id = first_new_id;
  p.disturbances_added = static_cast<std::size_t>(main().next_disturbance_id() - first_new_id);
  report_view(p);
  return Reply{};
}

SessionState LoopCore::state_now() const {
  SessionState st;
  st.step = steps();
  st.time = main().time();
  st.paused = paused_;
  st.speed = speed_;
  st.faulted = faulted();
  for (const auto& r : robots_) {
    if (!r->sim) continue;
    RobotStatus rs{r->id, std::nullopt, r->sim->fault().has_value()};
    if (r->sim->steps() > 0 || r->sim->fault()) rs.latest = StampedSample{r->id, step_wall_ns_, r->sim->last_sample()};
    st.robots.push_back(std::move(rs));
  }
  return st;
}

void LoopCore::reset_all() {
  for (auto& r : robots_) {
    if (!r->sim) continue;
    r->sim->reset();
    begin_run(*r);
  }
  status_.step.store(0, std::memory_order_release);
}

void LoopCore::apply(std::unique_ptr<PendingCommand> command) {
  PendingCommand& p = *command;
  // what changes the stepping ends a running StepN first (its reply: the state as it stands)
  if (std::holds_alternative<Resume>(p.command) || std::holds_alternative<Reset>(p.command) ||
      std::holds_alternative<LoadScenario>(p.command))
    finish_step_request();
  std::optional<EventKind> event;
  Reply r;
  try {
    std::visit(Overloaded{
                   [&](const ApplyActions& a) {
                     r = apply_actions(a, p);
                     event = EventKind::change_applied;
                   },
                   [&](const Pause&) {
                     paused_ = true;
                     status_.paused.store(true, std::memory_order_release);
                     event = EventKind::paused;
                   },
                   [&](const Resume&) {
                     paused_ = false;
                     timing_changed_ = true;
                     status_.paused.store(false, std::memory_order_release);
                     event = EventKind::resumed;
                   },
                   [&](const StepN& n) {
                     if (!paused_) {
                       r = refusal(ErrorCode::conflict, "steps", "single steps only while paused (pause first)");
                     } else if (faulted()) {
                       r = refusal(ErrorCode::conflict, "steps", "the main robot stopped on a fault: reset first");
                     } else if (step_request_) {
                       r = refusal(ErrorCode::conflict, "steps",
                                   "another step request is running (" + std::to_string(steps_left_) + " steps left)");
                     } else {
                       steps_left_ = n.steps;  // run_step_slice() replies once they are done
                       step_request_ = std::move(command);
                     }
                   },
                   [&](const Reset& reset) {
                     r = this->reset(reset, p);
                     event = EventKind::reset;
                   },
                   [&](const SetSpeed& s) {
                     if (!(s.factor == kUnlimitedSpeed || (s.factor >= kMinSpeed && s.factor <= kMaxSpeed))) {
                       r = refusal(ErrorCode::invalid, "speed", "must be in [0.1, 10] or unlimited");
                       return;
                     }
                     speed_ = s.factor;
                     timing_changed_ = true;
                     status_.speed.store(s.factor, std::memory_order_release);
                     event = EventKind::speed_changed;
                   },
                   [&](const AddGhost& g) {
                     r = add_ghost(g, p);
                     if (r.ok) event = EventKind::ghost_added;
                   },
                   [&](const RemoveGhost& g) {
                     Robot* ghost = g.robot == kMainRobot ? nullptr : find(g.robot);
                     if (!ghost) {
                       r = refusal(ErrorCode::not_found, "robot", "no ghost with id " + std::to_string(g.robot));
                       return;
                     }
                     ghost->sim.reset();
                     ghost->ring->begin_run(-1, 0);
                     report_view(p);
                     event = EventKind::ghost_removed;
                   },
                   [&](const GetController& g) {
                     if (robot(g.robot))
                       snapshot(p.snapshot);  // the worker writes the reply from it
                     else
                       r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                   },
                   [&](const GetRules& g) {
                     if (const Simulation* sim = robot(g.robot))
                       p.rules = rule_sets(*sim);
                     else
                       r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                   },
                   [&](const ExportSnapshot& g) {
                     if (const Simulation* sim = robot(g.robot))
                       p.rules = rule_sets(*sim);
                     else
                       r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                   },
                   [&](const ExportScenario&) {},  // the worker writes the body from its record
                   [&](const Fork& f) {
                     copy_robots(f.into->main, f.into->ghosts, f.into->ghost_ids);
                     f.into->next_ghost = next_ghost_;
                     set_timeline(*f.into, pending_timeline());
                   },
                   [&](const TakeAnchor&) {
                     auto a = std::make_shared<PastAnchor>();
                     a->step = steps();
                     copy_robots(a->main, a->ghosts, a->ghost_ids);
                     a->next_ghost = next_ghost_;
                     a->timeline = pending_timeline();
                     p.anchor = std::move(a);
                   },
                   [&](const LoadScenario& load) {
                     install(*load.start);  // what it replaces goes back to the worker with the command
                     p.rules = rule_sets(main());
                     report_view(p);
                     event = EventKind::scenario_loaded;
                   },
               },
               p.command);
  } catch (const std::exception& e) {
    fail(std::string(command_name(p.command)), &e);
    r = refusal(ErrorCode::internal, "", std::string("internal error: ") + e.what() + "; the session stopped");
    event.reset();
  } catch (...) {
    fail(std::string(command_name(p.command)), nullptr);
    r = refusal(ErrorCode::internal, "", "internal error; the session stopped");
    event.reset();
  }
  if (!command) return;  // a StepN now running in slices
  p.reply = std::move(r);
  reply(std::move(command), event);
}

Reply LoopCore::reset(const Reset& reset, PendingCommand& p) {
  if (reset.automatic && !faulted()) return refusal(ErrorCode::conflict, "", "no fault to reset: the main robot runs");
  p.fault = main().fault().value_or(Fault::none);
  p.limit = main().fault_limit();
  reset_all();
  p.rules = rule_sets(main());  // the warm-start sets the reset returned to
  report_view(p);
  return Reply{};
}

Reply LoopCore::add_ghost(const AddGhost& g, PendingCommand& p) {
  Robot* slot = nullptr;
  for (std::size_t k = 1; k < robots_.size() && !slot; ++k)
    if (!robots_[k]->sim) slot = robots_[k].get();
  if (!slot)
    return refusal(ErrorCode::conflict, "robot", "at most " + std::to_string(kMaxGhosts) + " ghosts; remove one first");
  if (faulted()) return refusal(ErrorCode::conflict, "robot", "the main robot stopped on a fault: reset first");
  std::optional<Simulation> ghost;
  try {
    ghost.emplace(make_ghost(main(), g.kind, g.params));
  } catch (const std::invalid_argument& e) {
    Action a;
    a.key = "controller";
    return refused_change(a, e);
  }
  slot->id = next_ghost_++;
  slot->sim = std::move(ghost);
  slot->ring->begin_run(slot->id, slot->sim->steps());  // its first sample is its own, at the next step
  slot->at_stop = {};
  slot->fault_sent = false;
  p.robot = slot->id;
  report_view(p);
  return Reply{};
}

void LoopCore::apply_due_timeline() {
  const Simulation& m = main();
  while (timeline_next_ < timeline_.size() &&
         is_due(timeline_times_[timeline_next_], m.time(), m.config().control_period))
    apply(std::move(timeline_[timeline_next_++]));
}

}  // namespace psplab::live
