#include "server/live/session_book.hpp"

#include <algorithm>

#include "engine/overloaded.hpp"
#include "server/io/rules_json.hpp"
#include "server/live/live_json.hpp"

namespace psplab::live {

using nlohmann::json;

namespace {

/// Pending or active at `now` (what the engine holds): neither removed nor ended.
bool held(const DisturbanceView& v, double now) { return !v.removed && now < v.end; }

const RobotSnapshot* find_robot(const LoopSnapshot& s, RobotId id) {
  for (const RobotSnapshot& r : s.robots)
    if (r.present && r.robot == id) return &r;
  return nullptr;
}

}  // namespace

SessionBook::SessionBook(const ScenarioStart& start, const LoopSnapshot& first,
                         const std::array<RuleSet, 3>& warm_start, std::string export_name)
    : export_name_(std::move(export_name)),
      info_(start.info),
      trajectory_(std::make_shared<const json>(start.trajectory)),
      control_period_(first.simulation.control_period) {
  publish(first);
  record_.restart(baseline(first, warm_start));
}

void SessionBook::take(OutItem& item) {
  if (item.command) take_command(*item.command);
  if (item.seq == 0 || item.kind != EventKind::fault) return;
  auto v = std::make_shared<SessionView>(*view_);  // the last view with the robot's fault in it
  v->version = ++version_;
  for (RobotView& r : v->robots)
    if (r.robot == item.robot) {
      r.fault = fault_text(item.fault, item.limit);
      r.fault_step = item.step;
      r.fault_time = item.time;
    }
  view_ = v;
  item.view = view_;
}

void SessionBook::take_command(PendingCommand& p) {
  if (!p.reply.ok) return;
  Reply& r = p.reply;
  std::visit(
      Overloaded{
          [&](const ApplyActions& a) { take_actions(p, a); },
          [&](const StepN&) { r.body = state_json(*p.state); },
          [&](const Reset& reset) {
            r.body = {{"auto", reset.automatic}};
            if (reset.automatic) r.body["fault"] = fault_text(p.fault, p.limit);
            clear_disturbances();
            record_.restart(baseline(p.snapshot, *p.rules));
          },
          [&](const AddGhost&) {
            r.body = {{"robot", p.robot},
                      {"controller", controller_json(controller_view(*find_robot(p.snapshot, p.robot)))}};
          },
          [&](const RemoveGhost& g) {
            r.body = {{"robot", g.robot}};
          },
          [&](const GetController& g) { r.body = controller_json(controller_view(*find_robot(p.snapshot, g.robot))); },
          [&](const GetRules&) { r.body = rule_sets_to_json(*p.rules, RuleFiring::written); },
          [&](const ExportSnapshot&) { r.body = rule_sets_to_json(*p.rules); },
          [&](const ExportScenario&) { r.body = record_.scenario(r.step, control_period_, export_name_); },
          [&](const LoadScenario& load) {
            info_ = load.start->info;
            trajectory_ = std::make_shared<const json>(load.start->trajectory);
            clear_disturbances();
            record_.restart(baseline(p.snapshot, *p.rules));
          },
          [&](const Fork& f) {
            f.into->info = info_;
            f.into->trajectory = *trajectory_;
          },
          [](const auto&) {},
      },
      p.command);
  if (p.view_changed) {
    publish(p.snapshot);
    p.view = view_;
  }
  if (const auto* load = std::get_if<LoadScenario>(&p.command)) {
    json robots = json::array();
    for (const RobotView& rv : view_->robots)
      robots.push_back({{"robot", rv.robot}, {"controller", controller_json(rv.controller)}});
    r.body = {{"scenario", {{"name", info_.name}, {"title", info_.title}, {"description", info_.description}}},
              {"robots", std::move(robots)},
              {"trajectory", load->start->trajectory}};
  }
}

void SessionBook::take_actions(PendingCommand& p, const ApplyActions& a) {
  record_.add(p.reply.step, control_period_, a.actions, a.robot);
  for (const Action& action : a.actions) {
    for (const Change& c : action.changes)
      p.what.push_back(describe_change(c, std::holds_alternative<SetTrajectory>(c) ? p.joined_over : 0.0));
    if (action.key == "trajectory") trajectory_ = std::make_shared<const json>(action.value);
  }
  follow_disturbances(p, a, p.reply.time);
  json ids = json::array();
  for (std::size_t k = 0; k < p.disturbances_added; ++k) ids.push_back(p.first_disturbance_id + k);
  p.reply.body = {{"disturbance_ids", std::move(ids)}};
}

void SessionBook::follow_disturbances(const PendingCommand& p, const ApplyActions& a, double now) {
  std::uint64_t next_id = p.first_disturbance_id;
  const auto remove = [&](DisturbanceView& v) {
    v.removed = true;
    v.end = now;
  };
  bool changed = false;
  for (const Action& action : a.actions)
    for (const Change& c : action.changes) {
      if (const auto* add = std::get_if<AddDisturbance>(&c)) {
        const double start = std::max(add->disturbance.start, now);  // as the engine starts it
        disturbances_.push_back({next_id++, action.value, start, start + add->disturbance.duration, false});
      } else if (const auto* rm = std::get_if<RemoveDisturbance>(&c)) {
        for (DisturbanceView& v : disturbances_)
          if (v.id == rm->id && held(v, now)) remove(v);
      } else if (std::holds_alternative<ClearDisturbances>(c)) {
        for (DisturbanceView& v : disturbances_)
          if (held(v, now)) remove(v);
      } else {
        continue;
      }
      changed = true;
    }
  if (!changed) return;
  shared_disturbances_ = nullptr;
  trim_disturbances(now);
}

void SessionBook::trim_disturbances(double now) {
  std::size_t gone = 0;
  for (const DisturbanceView& v : disturbances_) gone += held(v, now) ? 0 : 1;
  if (gone <= kEndedDisturbancesKept) return;
  std::size_t drop = gone - kEndedDisturbancesKept;  // the oldest: views are in order of their ids
  std::erase_if(disturbances_, [&](const DisturbanceView& v) {
    if (drop == 0 || held(v, now)) return false;
    --drop;
    return true;
  });
}

void SessionBook::clear_disturbances() {
  disturbances_.clear();
  shared_disturbances_ = nullptr;
}

void SessionBook::publish(const LoopSnapshot& s) {
  auto v = std::make_shared<SessionView>();
  v->version = ++version_;
  v->trajectory = trajectory_;
  if (!shared_disturbances_) shared_disturbances_ = std::make_shared<const std::vector<DisturbanceView>>(disturbances_);
  v->disturbances = shared_disturbances_;
  for (const RobotSnapshot& r : s.robots)
    if (r.present)
      v->robots.push_back(
          {r.robot, controller_view(r), r.fault == Fault::none ? "" : fault_text(r.fault, r.limit), r.steps, r.time});
  v->conditions = s.conditions;
  v->scenario = info_;
  v->simulation = s.simulation;
  view_ = v;
}

json SessionBook::baseline(const LoopSnapshot& s, const std::array<RuleSet, 3>& rules) const {
  return export_baseline(s.robot, s.simulation, *trajectory_, controller_view(s.robots[0]), rules);
}

}  // namespace psplab::live
