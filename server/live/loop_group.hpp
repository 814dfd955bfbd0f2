#pragma once
// One simulation thread that steps many sessions on one set of deadlines. A class of 30 sessions on
// 30 real-time threads sharing one CPU pays 30 wake-ups and context switches per millisecond and
// loses about 1 % of its steps (docs/load.md, "A class"); one thread that wakes once per period and
// steps every session that is due does the same work with one wake-up. A LiveSession joins a group
// at start() (its own group, of one, unless LiveConfig::group names a shared one) and leaves it at
// stop(); the group calls LoopMember::pass() for each member that is due, in the order they joined.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/live/loop_metrics.hpp"

namespace psplab::live {

/// When a member wants its next pass.
struct NextPass {
  enum class Kind {
    at_deadline,  ///< at `deadline_ns` (stepping in real time)
    soon,         ///< at the next pass, without waiting (as fast as possible, a StepN slice, a full outbox)
    on_wake,      ///< paused or faulted: at the next pass the group makes, or when a command wakes it
  };
  Kind kind = Kind::soon;
  std::int64_t deadline_ns = 0;  ///< with at_deadline: CLOCK_MONOTONIC [ns]
};

/// A session as a LoopGroup steps it (LiveSession's insides). Everything here runs on the group's
/// thread, one member at a time.
class LoopMember {
 public:
  /// One pass: commands, then one real-time step, or steps as fast as possible until `slice_end_ns`,
  /// or a StepN slice, or nothing while paused. `scheduled_ns` is the deadline the group woke for
  /// (the start of a restarted clock, so that restarted members share the group's deadlines), `woke_ns`
  /// the time this pass began. Never throws.
  virtual NextPass pass(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t slice_end_ns) = 0;
  /// The counters the group reports its thread's spin, CPU time and priority in.
  virtual LoopCounters& loop_counters() = 0;

 protected:
  ~LoopMember() = default;
};

/// How the group's thread runs.
struct LoopGroupConfig {
  bool realtime_priority = true;  ///< try SCHED_FIFO (kept while some member steps in real time)
  /// Sleep-then-spin before each deadline [ns] (0: sleeps to the deadline).
  std::int64_t spin_ns = 0;
  int cpu = -1;              ///< pins the thread to this CPU (-1: no pinning)
  std::size_t capacity = 1;  ///< most members at once
};

/// Most wall time [ns] a member that steps as fast as possible (or runs a StepN) gets per pass while
/// another member steps in real time, so that it delays the others' deadlines by no more than this.
inline constexpr std::int64_t kSharedSliceNs = 200'000;
/// A member whose deadline is this close after the pass's start is stepped in that pass [ns], so
/// that members whose clocks started apart still share the group's wake-ups.
inline constexpr std::int64_t kMergeWindowNs = 50'000;

/// The spin before a deadline is at most this share of the interval between the group's deadlines:
/// at 10x speed (100 µs periods) a full 100 µs spin would keep a SCHED_FIFO thread busy without a
/// pause, and another real-time thread pinned to its CPU (a second server's) would never run.
inline constexpr std::int64_t kSpinShareOfInterval = 4;

/// The spin [ns] before a deadline `interval_ns` after the last one: `spin_ns`, within a
/// kSpinShareOfInterval-th of the interval.
constexpr std::int64_t spin_within(std::int64_t spin_ns, std::int64_t interval_ns) {
  return std::max<std::int64_t>(0, std::min(spin_ns, interval_ns / kSpinShareOfInterval));
}

/// Most steps a real-time member makes in one pass when it is behind its deadlines (the due one and
/// the missed ones): a stall of the thread (the host taking the CPU away for milliseconds) is caught
/// up over the next passes, so that simulated time keeps up with the wall clock, without a burst
/// that holds the group's other members up for long.
inline constexpr int kCatchUpSteps = 4;
/// Behind by more periods than this (the machine suspended, a debugger), a member drops the lag
/// instead of catching it up.
inline constexpr std::int64_t kMaxLagPeriods = 200;

class LoopGroup {
 public:
  /// Starts the thread (it asks for its priority and pinning at once; see setup_message()).
  explicit LoopGroup(LoopGroupConfig config);
  /// Stops the thread. Every member must have left.
  ~LoopGroup();
  LoopGroup(const LoopGroup&) = delete;
  LoopGroup& operator=(const LoopGroup&) = delete;

  /// Adds a member, stepped from the next pass on. Throws std::length_error when the group is full.
  void join(LoopMember& member);
  /// Removes a member; once this returns, the thread no longer touches it. Call from another thread.
  void leave(LoopMember& member);
  /// Wakes the thread if it waits for a command (every member paused or faulted). Any thread.
  void wake();

  /// How the thread runs: priority (or why SCHED_FIFO was refused), pinning, timer slack, spin.
  const std::string& setup_message() const { return setup_message_; }
  bool realtime_granted() const { return realtime_granted_; }
  std::size_t member_count() const;

 private:
  void run();
  void setup();
  /// SCHED_FIFO while some member steps in real time; normal priority while members only step as
  /// fast as possible (the thread then never sleeps and would starve its CPU's other threads).
  void follow_members(bool realtime_member);

  LoopGroupConfig config_;
  std::vector<std::atomic<LoopMember*>> slots_;
  std::atomic<std::uint64_t> epoch_{0};  ///< odd while a pass runs (leave() waits for it to end)
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> ready_{false};
  mutable std::mutex members_mutex_;  ///< joiners and leavers among themselves (never the thread)
  std::string setup_message_;
  bool realtime_granted_ = false;
  bool fifo_now_ = false;  ///< thread only
  std::thread thread_;
};

}  // namespace psplab::live
