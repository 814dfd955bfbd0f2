#include "server/live/event_text.hpp"

#include <cmath>

namespace psplab::live {

using nlohmann::json;

Event describe_event(const OutItem& item) {
  Event e;
  e.seq = item.seq;
  e.kind = item.kind;
  e.step = item.step;
  e.time = item.time;
  const PendingCommand* p = item.command.get();
  switch (item.kind) {
    case EventKind::change_applied: {
      const auto& a = std::get<ApplyActions>(p->command);
      json actions = json::array();
      for (const Action& action : a.actions) actions.push_back({{action.key, action.value}});
      bool controller_only = !a.actions.empty();
      for (const Action& action : a.actions) controller_only = controller_only && is_controller_action(action);
      e.data = {{"robot", controller_only ? json(a.robot) : json(nullptr)},
                {"actions", actions},
                {"what", p->what},
                {"timeline", p->from_timeline}};
      std::string text;
      for (const std::string& w : p->what) text += (text.empty() ? "" : "; ") + w;
      e.description = text;
      break;
    }
    case EventKind::disturbance_started:
    case EventKind::disturbance_ended:
      e.data = {{"id", item.id}};
      e.description = "disturbance " + std::to_string(item.id) +
                      (item.kind == EventKind::disturbance_started ? " started" : " ended");
      break;
    case EventKind::rule_added:
    case EventKind::rule_pruned:
      e.data = {{"robot", item.robot}, {"joint", item.joint}, {"rules", item.rules}};
      e.description = std::string(item.kind == EventKind::rule_added ? "rule added" : "rule pruned") + " on joint " +
                      std::to_string(item.joint) + " of robot " + std::to_string(item.robot) +
                      ": R = " + std::to_string(item.rules);
      break;
    case EventKind::fault: {
      const std::string text = fault_text(item.fault, item.limit);
      e.data = {{"robot", item.robot},
                {"fault", to_string(item.fault)},
                {"limit", item.limit == Reach::ok ? json(nullptr) : json(to_string(item.limit))},
                {"text", text}};
      e.description = "robot " + std::to_string(item.robot) + " stopped: " + text;
      break;
    }
    case EventKind::hard_stop:
      e.data = {{"robot", item.robot}, {"joint", item.joint}};
      e.description =
          "robot " + std::to_string(item.robot) + " actuator " + std::to_string(item.joint) + " on a hard stop";
      break;
    case EventKind::paused: e.description = "paused"; break;
    case EventKind::resumed: e.description = "resumed"; break;
    case EventKind::reset:
      e.data = p->reply.body;
      e.description = p->reply.body.value("auto", false)
                          ? "auto reset after fault (" + p->reply.body.value("fault", "") + ")"
                          : "reset";
      break;
    case EventKind::speed_changed: {
      const double s = std::get<SetSpeed>(p->command).factor;
      e.data = {{"speed", std::isinf(s) ? json("max") : json(s)}};
      e.description = std::isinf(s) ? "speed: as fast as possible" : "speed ×" + json(s).dump();
      break;
    }
    case EventKind::ghost_added:
      e.data = p->reply.body;
      e.description = "ghost " + p->reply.body["robot"].dump() + " added";
      break;
    case EventKind::ghost_removed:
      e.data = p->reply.body;
      e.description = "ghost " + p->reply.body["robot"].dump() + " removed";
      break;
    case EventKind::scenario_loaded: {
      e.data = p->reply.body;
      const json& info = p->reply.body["scenario"];
      const std::string title = info.value("title", "");
      e.description = "scenario " + info["name"].dump() + " loaded" + (title.empty() ? "" : ": " + title);
      break;
    }
    case EventKind::events_lost:
      e.data = {{"count", item.id}};
      e.description = std::to_string(item.id) + " events lost";
      break;
  }
  return e;
}

}  // namespace psplab::live
