#pragma once
// One tier of a robot's history (session_history.hpp): a ring of HistoryRows, one slot per
// `stride` steps, holding the newest `capacity` slots of one run. Slot k holds step k·stride, so a
// step is never stored twice and needs no column of its own; the slots of steps that never came
// (samples the recorder missed) are not held and read as a gap. Memory is allocated once, in the
// constructor. Not synchronised: its owner locks.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "server/live/history_row.hpp"

namespace psplab::live {

/// A held row with its step.
struct TierRow {
  std::int64_t step = 0;
  HistoryRow row;
};

class HistoryTier {
 public:
  /// `stride` ≥ 1 steps per slot; `capacity` ≥ 1 slots.
  HistoryTier(std::int64_t stride, std::size_t capacity);

  std::int64_t stride() const { return stride_; }
  std::size_t capacity() const { return rows_.size(); }
  /// Bytes of its rows (what it holds in memory, full or not).
  std::size_t bytes() const { return rows_.size() * sizeof(HistoryRow); }

  /// Forgets every row (a new run).
  void clear() { first_ = end_; }
  /// Stores `row` as step `step` if the step is a multiple of the stride after the newest held
  /// one (else ignores it, and returns false); the oldest slots make room, the ones in between
  /// are not held.
  bool push(std::int64_t step, const HistoryRow& row);
  /// Appends the held rows with from ≤ step < to, oldest first.
  void copy(std::int64_t from, std::int64_t to, std::vector<TierRow>& out) const;
  /// Calls `visit(step, row)` for the held rows with from ≤ step < to, oldest first.
  template <class Visit>
  void for_each(std::int64_t from, std::int64_t to, Visit&& visit) const {
    const auto capacity = static_cast<std::int64_t>(rows_.size());
    const std::int64_t begin = std::max(first_, slot_at_or_after(from));
    const std::int64_t end = std::min(end_, slot_at_or_after(to));
    for (std::int64_t k = begin; k < end; ++k) {
      const HistoryRow& row = rows_[static_cast<std::size_t>(k % capacity)];
      if ((row.flags & kRowHeld) != 0) visit(k * stride_, row);
    }
  }
  /// Slots held or skipped from the oldest to the newest (at most the capacity).
  std::size_t span() const { return static_cast<std::size_t>(end_ - first_); }

 private:
  /// The first slot whose step is ≥ `step` (⌈step / stride⌉ for step ≥ 0, without overflow).
  std::int64_t slot_at_or_after(std::int64_t step) const {
    const std::int64_t s = std::max<std::int64_t>(step, 0);
    return s / stride_ + (s % stride_ != 0 ? 1 : 0);
  }

  std::vector<HistoryRow> rows_;
  std::int64_t stride_;
  std::int64_t first_ = 0;  ///< slot index (step / stride) of the oldest slot in the span
  std::int64_t end_ = 0;    ///< one past the newest slot index; first_ == end_: empty
};

}  // namespace psplab::live
