#pragma once
// What the simulation thread sends to the worker thread: command replies and events, queued without
// ever blocking or allocating on the simulation thread (LoopCore sends, LiveSession's worker drains).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/live/bounded_queue.hpp"
#include "server/live/command.hpp"
#include "server/live/doorbell.hpp"
#include "server/live/event.hpp"
#include "server/live/live_session.hpp"
#include "server/live/loop_metrics.hpp"
#include "server/live/loop_snapshot.hpp"

namespace psplab::live {

struct PastAnchor;  // session_past.hpp

/// A command on its way through the simulation thread and back to the worker. The simulation
/// thread fills only fixed storage (the snapshot, ids, numbers) and moves what it replaces in; the
/// worker writes the view, the descriptions and the reply body from them (session_book.hpp).
struct PendingCommand {
  Command command;
  ReplyHandler handler;                     ///< may be empty (scenario timeline entries)
  Reply reply;                              ///< filled by the simulation thread, its body by the worker
  std::vector<std::string> what;            ///< worker: descriptions of the applied changes
  std::shared_ptr<const SessionView> view;  ///< worker: the view after the command, null if unchanged
  /// The robots after the command: for a view when `view_changed`, for GetController's reply.
  LoopSnapshot snapshot;
  bool view_changed = false;
  /// GetRules, ExportSnapshot: the robot's rule bases (with firing); Reset, LoadScenario: the main
  /// robot's warm-start sets, for the export baseline. Copied on the simulation thread (reads and
  /// resets only: no change copies a rule).
  std::optional<std::array<RuleSet, 3>> rules;
  std::optional<SessionState> state;       ///< StepN: the state after its steps (the worker writes the body)
  std::uint64_t first_disturbance_id = 0;  ///< ApplyActions: id of the first disturbance it added
  std::size_t disturbances_added = 0;      ///< ApplyActions: how many (consecutive ids)
  double joined_over = 0;                  ///< ApplyActions with a trajectory: the blend's duration [s]
  RobotId robot = kMainRobot;              ///< AddGhost: the new ghost's id
  Fault fault = Fault::none;               ///< Reset: the main robot's fault before it (none if it ran)
  Reach limit = Reach::ok;                 ///< … and its workspace limit
  bool from_timeline = false;              ///< a scenario timeline entry (its event says so)
  /// The robots after a command that changes one, or a TakeAnchor (the worker adds the scenario
  /// info and trajectory and keeps it in the session's past, session_past.hpp).
  std::shared_ptr<PastAnchor> anchor;
};

/// One item the simulation thread sends to the worker: an event (seq ≠ 0), a command's reply
/// (command ≠ null), or both (a command that produced an event). Moving it never allocates.
struct OutItem {
  std::uint64_t seq = 0;  ///< event sequence number, 0 = no event
  EventKind kind = EventKind::change_applied;
  std::int64_t step = 0;                    ///< session step of the event
  double time = 0;                          ///< its simulated time [s]
  RobotId robot = kMainRobot;               ///< rule_added/pruned, fault, hard_stop
  int joint = -1;                           ///< rule_added/pruned, hard_stop
  int rules = 0;                            ///< rule_added/pruned: R after
  std::uint64_t id = 0;                     ///< disturbance id; events_lost: the count
  Fault fault = Fault::none;                ///< fault
  Reach limit = Reach::ok;                  ///< fault
  std::unique_ptr<PendingCommand> command;  ///< the reply, if this is one
  std::shared_ptr<const SessionView> view;  ///< worker, fault: the view with the robot's fault in it
  std::string message;                      ///< fault from an internal error: what went wrong (for the log)
};

/// Queues OutItems for the worker without ever blocking or allocating: if the queue is full, items
/// wait in a reserved overflow buffer; if that is full too, events are counted as lost and an
/// events_lost event follows once there is room.
class Outbox {
 public:
  Outbox(std::size_t capacity, LoopCounters& counters);
  /// Sends an event (assigns its seq) or a reply.
  void send(OutItem item, bool is_event);
  /// Retries what waits in the overflow buffer.
  void flush();
  /// Room for at least `n` more items now (queue free cells + overflow space).
  bool has_room(std::size_t n) const;
  /// Wakes the worker if anything reached the queue since the last call (the end of a loop pass).
  void ring_if_sent() {
    if (!sent_) return;
    sent_ = false;
    doorbell_.ring();
  }
  /// The worker sleeps on it (Doorbell::wait) when the queue is empty.
  Doorbell& doorbell() { return doorbell_; }
  BoundedQueue<OutItem>& queue() { return queue_; }
  std::uint64_t last_seq() const { return seq_; }

 private:
  BoundedQueue<OutItem> queue_;
  Doorbell doorbell_;
  bool sent_ = false;              ///< an item reached the queue since the last ring_if_sent()
  std::vector<OutItem> overflow_;  ///< reserved once; never grows
  std::size_t overflow_head_ = 0;
  LoopCounters& counters_;
  std::uint64_t seq_ = 0;
  std::uint64_t lost_ = 0;  ///< events lost since the last events_lost event
};

}  // namespace psplab::live
