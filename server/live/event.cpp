#include "server/live/event.hpp"

namespace psplab::live {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::change_applied: return "change_applied";
    case EventKind::disturbance_started: return "disturbance_started";
    case EventKind::disturbance_ended: return "disturbance_ended";
    case EventKind::rule_added: return "rule_added";
    case EventKind::rule_pruned: return "rule_pruned";
    case EventKind::fault: return "fault";
    case EventKind::hard_stop: return "hard_stop";
    case EventKind::paused: return "paused";
    case EventKind::resumed: return "resumed";
    case EventKind::reset: return "reset";
    case EventKind::speed_changed: return "speed_changed";
    case EventKind::ghost_added: return "ghost_added";
    case EventKind::ghost_removed: return "ghost_removed";
    case EventKind::scenario_loaded: return "scenario_loaded";
    case EventKind::events_lost: return "events_lost";
  }
  return "unknown";
}

nlohmann::json to_json(const Event& e) {
  return {{"seq", e.seq},   {"kind", to_string(e.kind)},    {"step", e.step},
          {"time", e.time}, {"description", e.description}, {"data", e.data}};
}

}  // namespace psplab::live
