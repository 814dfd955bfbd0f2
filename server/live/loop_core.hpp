#pragma once
// The simulation thread's state and work, without the thread: the robots (main + ghosts), command
// application at a step boundary, one lockstep step of every robot, sample publication and event
// emission. LiveSession runs it on its real-time thread; tests drive it directly (e.g. to count
// allocations of the steady-state step). Everything here runs on one thread at a time.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/live/bounded_queue.hpp"
#include "server/live/command.hpp"
#include "server/live/event.hpp"
#include "server/live/live_session.hpp"
#include "server/live/loop_metrics.hpp"
#include "server/live/sample_ring.hpp"
#include "server/io/scenario.hpp"

namespace psplab::live {

/// A command on its way through the simulation thread and back to the worker.
struct PendingCommand {
  Command command;
  ReplyHandler handler;                         ///< may be empty (scenario timeline entries)
  Reply reply;                                  ///< filled by the simulation thread
  std::vector<std::string> what;                ///< engine descriptions of the applied changes
  std::shared_ptr<const SessionView> view;      ///< the view after the command, null if unchanged
  std::optional<nlohmann::json> baseline;       ///< after a reset: the new export baseline
  bool from_timeline = false;                   ///< a scenario timeline entry (its event says so)
};

/// One item the simulation thread sends to the worker: an event (seq ≠ 0), a command's reply
/// (command ≠ null), or both (a command that produced an event). Moving it never allocates.
struct OutItem {
  std::uint64_t seq = 0;                   ///< event sequence number, 0 = no event
  EventKind kind = EventKind::change_applied;
  std::int64_t step = 0;                   ///< session step of the event
  double time = 0;                         ///< its simulated time [s]
  RobotId robot = kMainRobot;              ///< rule_added/pruned, fault, hard_stop
  int joint = -1;                          ///< rule_added/pruned, hard_stop
  int rules = 0;                           ///< rule_added/pruned: R after
  std::uint64_t id = 0;                    ///< disturbance id; events_lost: the count
  Fault fault = Fault::none;               ///< fault
  Reach limit = Reach::ok;                 ///< fault
  std::unique_ptr<PendingCommand> command; ///< the reply, if this is one
  std::shared_ptr<const SessionView> view; ///< fault: the view with the robot's fault in it
};

/// The session state the simulation thread publishes for lock-free reads.
struct SharedStatus {
  std::atomic<std::int64_t> step{0};
  std::atomic<bool> paused{false};
  std::atomic<double> speed{1.0};
  std::atomic<bool> faulted{false};
  std::atomic<std::uint32_t> wake{0};  ///< bumped by submit(): wakes a paused simulation thread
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
  BoundedQueue<OutItem>& queue() { return queue_; }
  std::uint64_t last_seq() const { return seq_; }

 private:
  BoundedQueue<OutItem> queue_;
  std::vector<OutItem> overflow_;  ///< reserved once; never grows
  std::size_t overflow_head_ = 0;
  LoopCounters& counters_;
  std::uint64_t seq_ = 0;
  std::uint64_t lost_ = 0;         ///< events lost since the last events_lost event
};

class LoopCore {
 public:
  /// Takes the robots, trajectory and timeline of `start` (scenario_start.hpp; its timeline is
  /// applied later, as commands, by apply_due_timeline()). `rings[k]` is the ring of robot slot k
  /// (slot 0 = main).
  LoopCore(ScenarioStart& start, const std::array<SampleRing*, 1 + kMaxGhosts>& rings, Outbox& outbox,
           SharedStatus& status, LoopCounters& counters);
  ~LoopCore();

  /// Applies one command at the current step boundary, fills its reply and sends it.
  void apply(std::unique_ptr<PendingCommand> command);
  /// Applies the scenario timeline entries that are due, then steps every running robot once and publishes; `wall_ns` stamps the samples. Returns false
  /// (doing nothing) while the main robot is faulted. No allocation in steady state.
  bool step(std::int64_t wall_ns);

  /// Initial speed and pause state (before the thread starts).
  void set_timing(double speed, bool paused) {
    speed_ = speed;
    paused_ = paused;
  }
  bool paused() const { return paused_; }
  double speed() const { return speed_; }
  bool faulted() const;
  std::int64_t steps() const;
  /// Set when a command changed the timing (resume, speed): the thread restarts its deadlines.
  bool take_timing_change();

  /// The first view and export baseline (for the worker, at construction).
  std::shared_ptr<const SessionView> make_view();
  nlohmann::json baseline() const;
  const Simulation& main() const;
  /// The robot with this id, or null.
  const Simulation* robot(RobotId id) const;

 private:
  struct Robot;
  Robot* find(RobotId id);
  std::vector<Robot*> active();
  void publish(Robot& r, std::int64_t wall_ns);
  void apply_due_timeline();
  void emit(OutItem item);
  void reply(std::unique_ptr<PendingCommand> command, std::optional<EventKind> event);
  Reply apply_actions(const ApplyActions& a, PendingCommand& p);
  void do_steps(std::int64_t n, std::int64_t wall_ns);
  void sync_disturbances(const std::vector<std::uint64_t>& ids_before, const std::vector<Action>& actions);
  Reply add_ghost(const AddGhost& g);
  Reply reset(const Reset& reset, PendingCommand& p);
  /// Swaps the robots, trajectory, scenario info and timeline of `start` in (what they replace stays
  /// in `start`), as at step 0.
  void install(ScenarioStart& start);
  void reset_all();
  SessionState state_now() const;

  /// Whether a disturbance of the main robot was seen active: 0 not yet, 1 active, 2 ended.
  struct DisturbanceTrack {
    std::uint64_t id;
    char state;
  };

  std::array<std::unique_ptr<Robot>, 1 + kMaxGhosts> robots_;  ///< slot 0 main; empty slots have no sim
  Outbox& outbox_;
  SharedStatus& status_;
  LoopCounters& counters_;
  nlohmann::json trajectory_json_;              ///< the current trajectory object
  ScenarioInfo info_;                           ///< the scenario started with or loaded last
  std::vector<DisturbanceView> disturbances_;   ///< since the start or reset
  std::vector<DisturbanceTrack> tracks_;        ///< parallel to main().disturbances()
  std::vector<std::unique_ptr<PendingCommand>> timeline_;  ///< scenario entries not yet due, by time
  std::vector<double> timeline_times_;          ///< their times [s]
  std::size_t timeline_next_ = 0;
  RobotId next_ghost_ = 1;
  std::uint64_t view_version_ = 0;
  bool paused_ = false;
  double speed_ = 1.0;
  bool timing_changed_ = false;
  std::int64_t step_wall_ns_ = 0;               ///< wall stamp of the current step (StepN reuses it)
};

/// Everything the simulation thread works on, built together for a scenario: counters, outbox,
/// shared status, one ring per robot slot and the core. LiveSession owns one; tests and benchmarks
/// drive one directly on their own thread.
struct LoopParts {
  /// The parts for `start` (prepare_start()); capacities are powers of two.
  LoopParts(ScenarioStart start, std::size_t sample_capacity, std::size_t outbox_capacity);
  /// The parts for `scenario` (prepare_start() here); `trajectory` is its trajectory object.
  LoopParts(const Scenario& scenario, const nlohmann::json& trajectory, std::size_t sample_capacity,
            std::size_t outbox_capacity);
  /// Applies a command at once (no handler; the reply goes to the outbox).
  void apply(Command command);
  /// Takes everything out of the outbox (what the worker would receive), in order.
  std::vector<OutItem> drain();

  LoopCounters counters;
  Outbox outbox;
  SharedStatus status;
  std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts> rings;
  std::unique_ptr<LoopCore> core;
};

}  // namespace psplab::live
