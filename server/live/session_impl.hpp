#pragma once
// LiveSession's insides (live_session.hpp), shared by the files that implement it:
// live_session.cpp (construction, the API, reads), realtime_loop.cpp (its passes on the group's thread) and
// session_worker.cpp (the worker thread: events, export record, replies, auto reset).
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/live/bounded_queue.hpp"
#include "server/live/event_log.hpp"
#include "server/live/live_session.hpp"
#include "server/live/loop_group.hpp"
#include "server/live/loop_parts.hpp"
#include "server/live/session_past.hpp"

namespace psplab::live {

using Clock = std::chrono::steady_clock;

struct LiveSession::Impl final : LoopMember {
  /// Parses the start scenario and builds the loop's parts; throws InputError naming a bad setting.
  /// With `start`, the robots, trajectory and info come from it (a fork), not from c.scenario.
  Impl(LiveConfig c, std::optional<ScenarioStart> start);

  void log(const std::string& line) const {
    if (config.log) config.log(line);
  }

  // --- the group's thread (realtime_loop.cpp) ---
  NextPass pass(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t slice_end_ns) override;
  LoopCounters& loop_counters() override { return counters(); }
  /// pass() without the guard: commands, then a step (or steps until the slice ends, or a StepN slice).
  NextPass step_pass(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t slice_end_ns);
  /// Applies queued commands while the outbox has room for their replies and events.
  void drain_commands();
  bool inbox_empty_hint() const { return inbox.free_cells() == inbox.capacity(); }

  // --- worker thread (session_worker.cpp) ---
  /// Handles one item: the book (view, reply body, export record), event log, handlers, the auto
  /// reset's deadline.
  void handle(OutItem& item);
  /// handle() that logs what it throws and goes on (the item is dropped; its reply may be lost).
  void handle_guarded(OutItem& item);
  /// With auto_reset on: a fault of the main robot sets the deadline of the session's own reset; a
  /// reset or a loaded scenario (by anyone) clears it.
  void follow_faults(const Event& e);
  /// Submits the automatic reset once it is due (through the queue like any client: the loop never
  /// waits for it; refused if someone reset first). A full queue is retried on the next pass.
  void auto_reset_if_due();
  /// Asks the loop for an anchor of the past when the newest is kAnchorSteps behind (or none).
  void anchor_if_due();
  /// Runs the jobs posted by LiveSession::branch().
  void run_jobs();
  /// LiveSession::submit() (any thread).
  SubmitStatus enqueue(Command command, ReplyHandler on_reply);
  /// Drains the outbox until the loop has ended, then refuses the commands it never took.
  void run_worker();

  LiveConfig config;
  Scenario scenario;
  BoundedQueue<std::unique_ptr<PendingCommand>> inbox;
  std::unique_ptr<LoopParts> parts;
  LoopCore* core = nullptr;
  LoopCounters& counters() { return parts->counters; }
  const LoopCounters& counters() const { return parts->counters; }
  Outbox& outbox() { return parts->outbox; }
  SharedStatus& status() { return parts->status; }
  const SharedStatus& status() const { return parts->status; }
  const std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts>& rings() const { return parts->rings; }
  std::string id;

  mutable std::mutex view_mutex;
  std::shared_ptr<const SessionView> view;
  EventLog events;
  EventHandler event_handler;
  std::optional<Clock::time_point> auto_reset_due;  ///< worker only: when to reset after a main-robot fault
  std::unique_ptr<SessionPast> past;                ///< written by the worker, read by any thread
  bool anchor_asked = false;                        ///< worker only: a TakeAnchor is on its way
  std::mutex jobs_mutex;
  std::vector<std::function<void()>> jobs;  ///< posted by branch(), run by the worker
  std::atomic<bool> has_jobs{false};

  std::atomic<bool> accepting{false};
  std::atomic<int> submitting{0};
  std::atomic<bool> loop_done{false};    ///< the session has left its group: the outbox gets no more items
  std::unique_ptr<LoopGroup> own_group;  ///< the thread of its own, when LiveConfig::group is null
  LoopGroup* group = nullptr;            ///< the group that steps it, from start()
  std::int64_t deadline = 0;             ///< group thread only: the next step's deadline [ns, CLOCK_MONOTONIC]
  bool clock_started = false;            ///< group thread only: `deadline` is set
  std::thread worker_thread;
  bool started = false, stopped = false;
};

}  // namespace psplab::live
