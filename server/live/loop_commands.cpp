// LoopCore's command application (loop_core.hpp): every command applies at a step boundary on
// the simulation thread, fills its reply and sends it with its event.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/overloaded.hpp"
#include "server/io/json_input.hpp"
#include "server/io/rules_json.hpp"
#include "server/live/live_json.hpp"
#include "server/live/loop_core.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_export.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

bool is_controller_change(const Change& c) {
  return std::holds_alternative<SetController>(c) || std::holds_alternative<SetControllerParam>(c) ||
         std::holds_alternative<SetControllerPreset>(c) ||
         std::holds_alternative<LoadRules>(c);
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
    return refusal(ErrorCode::invalid, action_field(action, *f), f->reason());
  return refusal(ErrorCode::invalid, action.key, e.what());
}

}  // namespace

void LoopCore::sync_disturbances(const std::vector<std::uint64_t>& ids_before, const std::vector<Action>& actions) {
  const Simulation& m = main();
  std::size_t next_action = 0;
  for (const Disturbance& d : m.disturbances()) {
    if (std::find(ids_before.begin(), ids_before.end(), d.id) != ids_before.end()) continue;
    while (next_action < actions.size() && actions[next_action].key != "disturbance") ++next_action;
    const json value = next_action < actions.size() ? actions[next_action++].value : json();
    disturbances_.push_back({d.id, value, d.start, d.start + d.duration, false});
  }
  for (DisturbanceView& v : disturbances_) {
    const bool held = std::any_of(m.disturbances().begin(), m.disturbances().end(),
                                  [&](const Disturbance& d) { return d.id == v.id; });
    if (!v.removed && !held) {
      v.removed = true;
      v.end = std::min(v.end, m.time());
    }
  }
  // the per-step start/end tracking, parallel to main().disturbances()
  std::vector<DisturbanceTrack> next;
  next.reserve(std::max<std::size_t>(64, m.disturbances().size()));
  for (const Disturbance& d : m.disturbances()) {
    DisturbanceTrack t{d.id, 0};
    for (const DisturbanceTrack& old : tracks_)
      if (old.id == d.id) t = old;
    next.push_back(t);
  }
  tracks_ = std::move(next);
}

Reply LoopCore::apply_actions(const ApplyActions& a, PendingCommand& p) {
  Robot* target = find(a.robot);
  if (!target) return refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(a.robot));
  std::vector<std::uint64_t> ids_before;
  for (const Disturbance& d : main().disturbances()) ids_before.push_back(d.id);
  for (const Action& action : a.actions)
    for (const Change& c : action.changes)
      if (const auto* rm = std::get_if<RemoveDisturbance>(&c);
          rm && std::find(ids_before.begin(), ids_before.end(), rm->id) == ids_before.end())
        return refusal(ErrorCode::not_found, action.key,
                       "no disturbance with id " + std::to_string(rm->id) + " since the start or the last reset");
  // Apply to copies first, so that a refusal on any robot leaves every robot as it was.
  std::vector<std::pair<Robot*, Simulation>> copies;
  copies.reserve(robots_.size());
  for (auto& r : robots_)
    if (r->sim) copies.emplace_back(r.get(), *r->sim);
  Simulation* target_copy = nullptr;
  for (auto& [r, sim] : copies)
    if (r == target) target_copy = &sim;
  const std::size_t log_before = target_copy->change_log().size();
  for (const Action& action : a.actions) {
    try {
      for (const Change& c : action.changes) {
        if (is_controller_change(c)) {
          target_copy->apply(c);
          continue;
        }
        for (auto& [r, sim] : copies) sim.apply(c);
      }
    } catch (const std::invalid_argument& e) {
      return refused_change(action, e);
    }
  }
  const auto& log = target_copy->change_log();
  for (std::size_t i = log_before; i < log.size(); ++i) p.what.push_back(log[i].what);
  for (auto& [r, sim] : copies) r->sim = std::move(sim);
  for (const Action& action : a.actions)
    if (action.key == "trajectory") trajectory_json_ = action.value;
  sync_disturbances(ids_before, a.actions);
  Reply r;
  json ids = json::array();
  for (const Disturbance& d : main().disturbances())
    if (std::find(ids_before.begin(), ids_before.end(), d.id) == ids_before.end()) ids.push_back(d.id);
  r.body = {{"disturbance_ids", ids}};
  p.view = make_view();
  return r;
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
    r->ring->begin_run(r->id, 0);
    r->at_stop = {};
    r->fault_sent = false;
  }
  disturbances_.clear();
  tracks_.clear();
  status_.step.store(0, std::memory_order_release);
}

void LoopCore::apply(std::unique_ptr<PendingCommand> command) {
  PendingCommand& p = *command;
  std::optional<EventKind> event;
  Reply r;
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
                   } else {
                     do_steps(n.steps, std::chrono::steady_clock::now().time_since_epoch().count());
                     r.body = state_json(state_now());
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
                   r = add_ghost(g);
                   if (r.ok) {
                     p.view = make_view();
                     event = EventKind::ghost_added;
                   }
                 },
                 [&](const RemoveGhost& g) {
                   Robot* ghost = g.robot == kMainRobot ? nullptr : find(g.robot);
                   if (!ghost) {
                     r = refusal(ErrorCode::not_found, "robot", "no ghost with id " + std::to_string(g.robot));
                     return;
                   }
                   ghost->sim.reset();
                   ghost->ring->begin_run(-1, 0);
                   r.body = {{"robot", g.robot}};
                   p.view = make_view();
                   event = EventKind::ghost_removed;
                 },
                 [&](const GetController& g) {
                   if (const Simulation* sim = robot(g.robot)) r.body = controller_json(controller_view(*sim));
                   else r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                 },
                 [&](const GetRules& g) {
                   if (const Simulation* sim = robot(g.robot)) r.body = rules_with_firing_json(*sim);
                   else r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                 },
                 [&](const ExportSnapshot& g) {
                   const Simulation* sim = robot(g.robot);
                   if (!sim) {
                     r = refusal(ErrorCode::not_found, "robot", "no robot with id " + std::to_string(g.robot));
                     return;
                   }
                   std::array<RuleSet, 3> sets;
                   for (int j = 0; j < 3; ++j) sets[static_cast<std::size_t>(j)] = sim->controller(j).export_rules();
                   r.body = rule_sets_to_json(sets);
                 },
                 [&](const ExportScenario&) {},  // the worker writes the body from its record
                 [&](const LoadScenario& load) {
                   install(*load.start);  // what it replaces goes back to the worker with the command
                   p.baseline = baseline();
                   p.view = make_view();
                   json robots = json::array();
                   for (const RobotView& rv : p.view->robots)
                     robots.push_back({{"robot", rv.robot}, {"controller", controller_json(rv.controller)}});
                   r.body = {
                       {"scenario", {{"name", info_.name}, {"title", info_.title}, {"description", info_.description}}},
                       {"robots", robots},
                       {"trajectory", trajectory_json_}};
                   event = EventKind::scenario_loaded;
                 },
             },
             p.command);
  p.reply = std::move(r);
  reply(std::move(command), event);
}

Reply LoopCore::reset(const Reset& reset, PendingCommand& p) {
  if (reset.automatic && !faulted()) return refusal(ErrorCode::conflict, "", "no fault to reset: the main robot runs");
  Reply r;
  r.body = {{"auto", reset.automatic}};
  if (reset.automatic) r.body["fault"] = main().fault_text();
  reset_all();
  p.baseline = baseline();
  p.view = make_view();
  return r;
}

Reply LoopCore::add_ghost(const AddGhost& g) {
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
  slot->ring->begin_run(slot->id, slot->sim->steps());
  slot->at_stop = {};
  slot->fault_sent = false;
  Reply r;
  r.body = {{"robot", slot->id}, {"controller", controller_json(controller_view(*slot->sim))}};
  return r;
}

void LoopCore::apply_due_timeline() {
  const Simulation& m = main();
  while (timeline_next_ < timeline_.size() &&
         is_due(timeline_times_[timeline_next_], m.time(), m.config().control_period))
    apply(std::move(timeline_[timeline_next_++]));
}

}  // namespace psplab::live
