#pragma once
// The simulation thread's state and work, without the thread: the robots (main + ghosts), command
// application at a step boundary (loop_commands.cpp), one lockstep step of every robot, sample
// publication and event emission (loop_core.cpp). LiveSession runs it on its real-time thread;
// tests drive it directly through LoopParts (e.g. to count allocations of the steady-state step).
// Everything here runs on one thread at a time.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server/io/scenario.hpp"
#include "server/live/command.hpp"
#include "server/live/event.hpp"
#include "server/live/live_session.hpp"
#include "server/live/loop_metrics.hpp"
#include "server/live/outbox.hpp"
#include "server/live/sample_ring.hpp"

namespace psplab::live {

struct ScenarioStart;

/// The session state the simulation thread publishes for lock-free reads.
struct SharedStatus {
  std::atomic<std::int64_t> step{0};
  std::atomic<bool> paused{false};
  std::atomic<double> speed{1.0};
};

/// Most steps of one StepN slice, and its wall-time budget: between slices the loop applies other
/// commands, so that a long StepN holds no one up for more than about a millisecond.
inline constexpr std::int64_t kStepSliceSteps = 2000;
inline constexpr std::int64_t kStepSliceBudgetNs = 1'000'000;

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
  /// Applies the scenario timeline entries that are due, then steps every running robot once and publishes; `wall_ns`
  /// stamps the samples. Each robot's step is given the compute time of its controller's half as measured here
  /// (CLOCK_MONOTONIC). Returns false (doing nothing) while the main robot is faulted. No allocation in steady state.
  bool step(std::int64_t wall_ns);
  /// While paused, a StepN runs in slices between commands: runs the next slice (at most
  /// kStepSliceSteps steps, or until `end_ns` of CLOCK_MONOTONIC, whichever is first; at least one
  /// step) and replies once the steps are done. False when no StepN is running.
  bool run_step_slice(std::int64_t end_ns);
  bool stepping() const { return step_request_ != nullptr; }
  /// An exception nothing foresaw, at `where`: faults every robot (the last good states kept; the
  /// fault event carries the message to the log) so that the session stops until reset.
  void fail(const std::string& where, const std::exception* e);
  /// Replies to the running StepN, if any, with the state now (its steps done, or cut short).
  void finish_step_request();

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

  /// Every robot slot as it is now (allocates nothing).
  void snapshot(LoopSnapshot& out) const;
  /// Copies of the main robot and of every ghost not stopped by a fault, with the ghosts' ids (Fork,
  /// TakeAnchor).
  void copy_robots(std::optional<Simulation>& main, std::array<std::optional<Simulation>, kMaxGhosts>& ghosts,
                   std::array<RobotId, kMaxGhosts>& ghost_ids) const;
  /// The scenario timeline's entries not yet applied: (time [s], command), by time (Fork, TakeAnchor).
  std::vector<std::pair<double, Command>> pending_timeline() const;
  /// Replays only (branch_replay.hpp): sets each running robot's last compute time (the one step()
  /// measured and gave it), which LoopTiming::measured feeds to its next step, to `measured(id)` [s]
  /// (the recorded run's).
  void set_compute_times(const std::function<double(RobotId)>& measured);
  const Simulation& main() const;
  /// The robot with this id, or null.
  const Simulation* robot(RobotId id) const;

 private:
  /// One robot slot: the main robot (slot 0) or a ghost.
  struct Robot {
    RobotId id = kMainRobot;
    std::optional<Simulation> sim;  ///< empty: a free ghost slot
    SampleRing* ring = nullptr;
    std::array<bool, 3> at_stop{};  ///< at a hard stop in the last published sample
    bool fault_sent = false;
  };
  Robot* find(RobotId id);
  std::vector<Robot*> active();
  void publish(Robot& r, std::int64_t wall_ns);
  void begin_run(Robot& r);
  void apply_due_timeline();
  void emit(OutItem item);
  bool step_robots(std::int64_t wall_ns);
  void fault_event(Robot& r, std::string message);
  void reply(std::unique_ptr<PendingCommand> command, std::optional<EventKind> event);
  Reply apply_actions(const ApplyActions& a, PendingCommand& p);
  /// Fills the command's snapshot for the view the worker publishes after it.
  void report_view(PendingCommand& p) const;
  Reply add_ghost(const AddGhost& g, PendingCommand& p);
  Reply reset(const Reset& reset, PendingCommand& p);
  /// Swaps the robots and timeline of `start` in (what they replace stays in `start`), as at step 0.
  void install(ScenarioStart& start);
  void reset_all();
  SessionState state_now() const;

  std::array<std::unique_ptr<Robot>, 1 + kMaxGhosts> robots_;  ///< slot 0 main; empty slots have no sim
  Outbox& outbox_;
  SharedStatus& status_;
  LoopCounters& counters_;
  std::unique_ptr<PendingCommand> step_request_;           ///< the StepN running in slices, if any
  std::int64_t steps_left_ = 0;                            ///< its steps still to run
  std::vector<std::unique_ptr<PendingCommand>> timeline_;  ///< scenario entries not yet due, by time
  std::vector<double> timeline_times_;                     ///< their times [s]
  std::size_t timeline_next_ = 0;
  RobotId next_ghost_ = 1;
  bool paused_ = false;
  double speed_ = 1.0;
  bool timing_changed_ = false;
  std::int64_t step_wall_ns_ = 0;  ///< wall stamp of the current step (StepN reuses it)
};

}  // namespace psplab::live
