#pragma once
// A session's recent past, kept so that a new session can branch from any step of it
// (docs/protocol.md, "Branching"):
//   * anchors: copies of every robot at a step boundary, which the worker asks the simulation
//     thread for (a TakeAnchor command, a rare allocation like a Fork) every kAnchorSteps steps;
//   * the changes applied since (every ApplyActions, AddGhost and RemoveGhost that succeeded; the
//     scenario timeline's entries come with the anchor), with the step they were applied at;
//   * per robot, the compute time the loop measured of each step (Sample::compute_time, the Δt the
//     next step's C_t sees under LoopTiming::measured), read from the session's sample rings.
// The engine is deterministic but for that Δt, so copies of the robots at an anchor, driven through
// the same changes at the same steps and fed the recorded compute times (branch_replay.hpp), reach
// every later step bit for bit.
//
// What it keeps: the current run's last kPastSeconds of simulated time (a reset or a loaded scenario
// starts the steps over, and the past with them), at most kMaxPastChanges changes (a flood of
// commands shortens the span instead of growing the memory).
//
// Threads: the session's worker writes it (add_anchor, add_change, start_run, follow); any thread
// reads it.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"
#include "server/live/command.hpp"
#include "server/live/compact_ticks.hpp"
#include "server/live/live_session.hpp"
#include "server/live/outbox.hpp"
#include "server/live/sample_ring.hpp"

namespace psplab::live {

inline constexpr double kPastSeconds = 600;             ///< [s] of simulated time a branch may go back
inline constexpr std::int64_t kAnchorSteps = 2000;      ///< steps at most between anchors of a running session
inline constexpr std::size_t kMaxPastChanges = 20'000;  ///< changes held at most (33 per simulated second)

/// The robots of a session at one step boundary, as the simulation thread copied them (TakeAnchor).
struct PastAnchor {
  std::uint64_t seq = 0;  ///< worker: its place among the anchors and changes, in the order applied
  std::int64_t step = 0;  ///< the main robot's Simulation::steps() there (the next step is `step`)
  std::optional<Simulation> main;
  /// The ghost slots; empty: no ghost, or one stopped on a fault.
  std::array<std::optional<Simulation>, kMaxGhosts> ghosts;
  std::array<RobotId, kMaxGhosts> ghost_ids{};  ///< each copied ghost's id
  RobotId next_ghost = 1;                       ///< the id the next ghost gets
  /// The scenario timeline's entries not yet applied: (time [s], command), by time. A replay plays
  /// them as the loop did, so the changes below leave them out.
  std::vector<std::pair<double, Command>> timeline;
  // Filled by the worker from the session's view after the command:
  ScenarioInfo info;
  std::shared_ptr<const nlohmann::json> trajectory;  ///< the trajectory object as given
};

/// A command that changed the robots, as applied.
struct PastChange {
  std::uint64_t seq = 0;       ///< its place among the anchors and changes
  std::int64_t step = 0;       ///< the step boundary it was applied at (Reply::step)
  Command command;             ///< ApplyActions (not a timeline entry's), AddGhost or RemoveGhost
  RobotId robot = kMainRobot;  ///< AddGhost: the ghost it made
};

/// One robot's recorded compute times [ns] of steps first_step, first_step + 1, …
struct ComputeTimes {
  RobotId robot = kMainRobot;
  std::int64_t first_step = 0;
  std::vector<std::uint32_t> ns;
};

/// The steps a branch may start from now.
struct PastRange {
  bool any = false;             ///< false: nothing recorded yet (or since the last reset)
  std::int64_t first_step = 0;  ///< the oldest step
  std::int64_t last_step = 0;   ///< the newest step (a step whose sample is recorded)
  std::size_t anchors = 0;      ///< anchors held
  std::size_t bytes = 0;        ///< [bytes] held, about (anchors as copied, compute times)
};

/// What a replay from an anchor needs, copied out of the past (branch_replay.hpp).
struct BranchPlan {
  std::shared_ptr<const PastAnchor> anchor;
  std::int64_t at_step = 0;
  std::vector<PastChange> changes;    ///< after the anchor, at steps ≤ at_step, in order
  std::vector<ComputeTimes> compute;  ///< per robot: its steps from the anchor (or its creation) on
};

/// Why a branch cannot start at the asked step (field "at_step" of the request).
class BranchError : public std::runtime_error {
 public:
  BranchError(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

/// "the compute times of robot R between steps A and B were not all recorded …" (a replay's refusal).
std::string gap_text(RobotId robot, std::int64_t from, std::int64_t to);

/// A compute time [s] as the loop measured it, in whole clock ticks [ns]; none when `seconds` is not
/// exactly such a value below 4.29 s (compute_seconds() gives it back bit for bit).
std::optional<std::uint32_t> compute_ticks(double seconds);
/// The compute time [s] of `ticks` [ns], as the loop computes it from a clock interval (interval_seconds).
double compute_seconds(std::uint32_t ticks);

class SessionPast {
 public:
  /// `control_period` [s] (> 0) sets how many steps kPastSeconds is.
  explicit SessionPast(double control_period);

  // --- the worker, in the order the simulation thread applied them ---
  /// What the past keeps of a command's reply, `view` the session's view after it: a TakeAnchor's
  /// anchor (moved out, with the view's scenario info and trajectory), a change that succeeded, or
  /// the start of a run (a reset or a loaded scenario: everything before goes).
  void take(PendingCommand& p, const SessionView& view);
  /// Keeps `anchor` (its info and trajectory filled).
  void add_anchor(std::shared_ptr<PastAnchor> anchor);
  /// Keeps a change that succeeded (ApplyActions, AddGhost, RemoveGhost; others are ignored).
  void add_change(std::int64_t step, const Command& command, RobotId new_robot);
  /// A reset or a loaded scenario: the steps start over and everything before goes.
  void start_run();
  /// Records the compute times the rings hold beyond what was read before (a ring that ran on past
  /// unread samples leaves a gap: the robot's record starts again after it).
  void follow(const std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts>& rings);
  /// The newest anchor's step, if any (the worker asks for the next one kAnchorSteps later).
  std::optional<std::int64_t> newest_anchor_step() const;

  // --- any thread ---
  PastRange range() const;
  /// The anchor at or before `at_step`, the changes and the compute times to replay from it to
  /// `at_step`. Throws BranchError: not_found for a step outside range(), conflict when a robot's
  /// compute times have a gap there.
  BranchPlan plan(std::int64_t at_step) const;

 private:
  struct Timing {
    RobotId robot = kMainRobot;
    std::uint64_t run = 0;  ///< the ring run (its slot's) the times come from
    std::int64_t first_step = 0;
    CompactTicks ns;  ///< the compute time of each step from first_step on [ns]
    std::int64_t end_step() const { return first_step + static_cast<std::int64_t>(ns.size()); }
  };
  /// Where the reading of one slot's ring is.
  struct Cursor {
    std::uint64_t run = 0;       ///< 0: not read yet
    std::int64_t next_step = 0;  ///< the step to read next
  };
  Timing* timing(RobotId robot);
  const Timing* timing(RobotId robot) const;
  PastRange range_locked() const;
  /// Drops anchors older than the span (keeping the one that starts it), changes before the oldest
  /// anchor, and the compute times no anchor or change needs. Under mutex_.
  void trim();

  std::int64_t span_steps_;
  mutable std::mutex mutex_;
  std::uint64_t seq_ = 0;
  std::deque<std::shared_ptr<const PastAnchor>> anchors_;  ///< oldest first
  std::deque<PastChange> changes_;                         ///< oldest first
  std::vector<Timing> timings_;
  std::array<Cursor, 1 + kMaxGhosts> cursors_;  ///< the worker's only
  std::vector<StampedSample> scratch_;          ///< the worker's only
  std::size_t anchor_bytes_ = 0;
};

}  // namespace psplab::live
