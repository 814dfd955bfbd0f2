#pragma once
// One session's history (docs/protocol.md, "GET /history"): per robot of the session (the main
// robot and each ghost), the last 60 s at full rate and the last 10 minutes every 100 steps (at
// the default 1 ms control period), as compact rows (history_row.hpp) in two tiers
// (history_tier.hpp). The history recorder (history_recorder.hpp) fills it off the simulation
// thread from the session's sample rings; the routes read it from any thread.
//
// Runs: the history holds each robot's current run. A reset or a loaded scenario starts the run
// over (steps from 0) and its history with it, as the dashboard's plots do; a removed ghost's
// history goes with it; a forked session's starts at the fork.
//
// Budget: at most kHistoryBudgetBytes per session, by construction. A tier's rows are allocated
// when its robot first appears and freed when it goes; a robot's tiers hold at most
// kMaxFineRows + kMaxCoarseRows rows of 56 bytes (a fine row at most every kFineRowPeriod, a coarse
// one every kCoarseRowPeriod), and a session has at most 1 + kMaxGhosts robots.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "server/live/history_tier.hpp"
#include "server/live/sample_ring.hpp"

namespace psplab::live {

inline constexpr double kFineSeconds = 60;            ///< [s] of simulated time kept at the fine stride
inline constexpr double kCoarseSeconds = 600;         ///< [s] kept at the coarse stride
inline constexpr double kTierMargin = 1;              ///< [s] more per tier, for the poll's lag behind the ring
inline constexpr double kFineRowPeriod = 1e-3;        ///< [s] of simulated time at least between fine rows
inline constexpr double kCoarseRowPeriod = 0.1;       ///< [s] at least between coarse rows
inline constexpr std::size_t kMaxFineRows = 61'000;   ///< (kFineSeconds + kTierMargin) / kFineRowPeriod
inline constexpr std::size_t kMaxCoarseRows = 6'010;  ///< (kCoarseSeconds + kTierMargin) / kCoarseRowPeriod
/// [bytes] of rows one session holds at most: 16 MB.
inline constexpr std::size_t kHistoryBudgetBytes = 16'000'000;
static_assert((1 + kMaxGhosts) * (kMaxFineRows + kMaxCoarseRows) * sizeof(HistoryRow) <= kHistoryBudgetBytes);

/// The strides and sizes of a session's tiers, from its control period.
struct HistoryLayout {
  double control_period = 1e-3;      ///< [s]
  std::int64_t fine_stride = 1;      ///< steps per fine row: 1 (full rate) unless the period is below 1 ms
  std::int64_t coarse_stride = 100;  ///< steps per coarse row, a multiple of fine_stride (100 at 1 ms)
  std::size_t fine_rows = kMaxFineRows;
  std::size_t coarse_rows = kMaxCoarseRows;

  /// The layout for `control_period` [s] (> 0).
  static HistoryLayout for_period(double control_period);
  /// [bytes] of one robot's rows.
  std::size_t robot_bytes() const { return (fine_rows + coarse_rows) * sizeof(HistoryRow); }
};

/// What the history reads of a session: its robots now and their rings (a LiveSession, or a fake).
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// The robots stepped now, main first.
  virtual std::vector<RobotId> robots() const = 0;
  /// As LiveSession::copy_since(); RingRead::run tells the runs apart (0: no such robot).
  virtual RingRead copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out,
                              std::size_t max) const = 0;
};

/// What SessionHistory::copy() found of one robot.
struct HistoryCopy {
  bool found = false;           ///< the robot has been recorded
  std::uint64_t run = 0;        ///< the ring's run the rows come from (RingRead::run)
  std::int64_t next_step = 0;   ///< one past the newest step recorded: the ring holds the steps after
  std::vector<TierRow> fine;    ///< held fine rows with step ≥ from, oldest first
  std::vector<TierRow> coarse;  ///< held coarse rows with step ≥ from, oldest first
};

class SessionHistory {
 public:
  explicit SessionHistory(double control_period);

  const HistoryLayout& layout() const { return layout_; }

  /// Records what is new in `source`'s rings (one thread at a time: the recorder's): tracks for
  /// new robots, none for robots gone, a track started over for a new run. `scratch` is reused.
  void poll(const SampleSource& source, std::vector<StampedSample>& scratch);

  // --- any thread ---
  /// The rows of `robot` with step ≥ `from`.
  HistoryCopy copy(RobotId robot, std::int64_t from) const;
  /// Calls `visit(step, row)` for the fine rows of `robot` with step ≥ `from`, oldest first,
  /// under the history's lock (nothing copied); false if the robot has not been recorded.
  template <class Visit>
  bool for_each_fine(RobotId robot, std::int64_t from, Visit&& visit) const {
    const std::lock_guard lock(mutex_);
    for (const auto& t : tracks_)
      if (t && t->robot == robot && t->run != 0) {
        t->fine.for_each(from, t->next_step, visit);
        return true;
      }
    return false;
  }
  /// [bytes] of the rows held now (allocated for the robots present; ≤ kHistoryBudgetBytes).
  std::size_t bytes() const;
  /// Samples the rings overwrote before a poll read them (recorded as gaps).
  std::uint64_t missed() const { return missed_.load(std::memory_order_relaxed); }

 private:
  struct Track {
    Track(RobotId id, const HistoryLayout& layout);
    RobotId robot;
    std::uint64_t run = 0;       ///< RingRead::run of its rows; 0 before the first read
    std::int64_t next_step = 0;  ///< the step to ask the ring for next
    HistoryTier fine, coarse;
  };
  /// Reads one robot's new samples into its track, in chunks.
  void record(Track& track, const SampleSource& source, std::vector<StampedSample>& scratch);

  HistoryLayout layout_;
  mutable std::mutex mutex_;  ///< guards the tracks' contents for readers; the poll is their only writer
  std::array<std::unique_ptr<Track>, 1 + kMaxGhosts> tracks_;
  std::vector<TierRow> encoded_;  ///< the poll's rows before they go in, encoded outside the lock
  std::atomic<std::uint64_t> missed_{0};
};

}  // namespace psplab::live
