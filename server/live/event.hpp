#pragma once
// Events of a live session: what every client is told, in order, with a sequence number that
// increases by one per event (1, 2, 3, … for the session's life, across resets), so a
// reconnecting client can ask for what it missed (LiveSession::events_since).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "server/live/command.hpp"

namespace psplab::live {

enum class EventKind {
  /// data: {"robot", "actions": [{key: value}…], "what": [engine descriptions], "timeline": true when
  /// the scenario's timeline applied it}
  change_applied,
  disturbance_started,  ///< data: {"id"} (main robot's clock)
  disturbance_ended,    ///< data: {"id"}
  rule_added,           ///< data: {"robot", "joint", "rules": R after the addition}
  rule_pruned,          ///< data: {"robot", "joint", "rules"}
  fault,                ///< data: {"robot", "fault", "limit", "text"}: the robot stopped ("text": fault + limit)
  hard_stop,            ///< data: {"robot", "joint"}: an actuator reached a stroke hard stop
  paused,               ///< data: {}
  resumed,              ///< data: {}
  reset,                ///< data: {"auto": bool, "fault"?: what stopped the main robot (auto resets)}
  speed_changed,        ///< data: {"speed": factor or "max"}
  ghost_added,          ///< data: {"robot", "controller": {"kind", "params"}}
  ghost_removed,        ///< data: {"robot"}
  /// data: {"scenario": {"name", "title", "description"}, "robots": [{"robot", "controller"}],
  /// "trajectory"}: the session was reset into a posted scenario (LoadScenario)
  scenario_loaded,
  events_lost,  ///< data: {"count"}: the simulation thread's event queue overflowed (should never happen)
};

/// "change_applied", "disturbance_started", …
std::string_view to_string(EventKind kind);

/// One event as clients see it.
struct Event {
  std::uint64_t seq = 0;  ///< 1, 2, 3, …: no gaps inside the session
  EventKind kind = EventKind::change_applied;
  std::int64_t step = 0;    ///< session step at which it happened (the first step that runs with a change)
  double time = 0;          ///< simulated time of that step [s]
  std::string description;  ///< one human-readable line
  nlohmann::json data = nlohmann::json::object();  ///< kind-specific fields (see EventKind)
};

/// {"seq", "kind", "step", "time", "description", "data"}.
nlohmann::json to_json(const Event& event);

/// What events_since() returns.
struct EventBatch {
  std::vector<Event> events;  ///< in order, seq increasing by one
  /// The reader asked for events older than the log keeps: it missed this many (0 = none).
  std::uint64_t missed = 0;
  std::uint64_t next_seq = 1;  ///< pass it to the next events_since() call
  /// The reader asked for events beyond the newest one + 1 (a seq of another session, or of this
  /// server before a restart): nothing is replayed and next_seq is the next live event's.
  bool reset = false;
};

}  // namespace psplab::live
