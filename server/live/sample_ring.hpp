#pragma once
// A fixed-capacity ring of samples with one writer (the simulation thread) and any number of
// readers on other threads. Each slot has a sequence number (a per-slot seqlock): a reader copies
// the slot and keeps the copy only if the sequence number was even and unchanged around the copy,
// so it never sees a half-written sample and never blocks the writer. A slot holds its sample as
// atomic words, written with release and read with acquire stores and loads (plain moves on x86):
// a reader may copy a slot while the writer rewrites it, which with plain memory would be a data
// race, and the orders make the sequence check sound without fences (which ThreadSanitizer cannot
// see). Memory is allocated once, in the constructor.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "engine/simulation.hpp"
#include "server/io/sample_fields.hpp"
#include "server/live/command.hpp"

namespace psplab::live {

/// A sample as published by the simulation thread: robot, wall_ns and the sample (the record the
/// sample field table reads, server/io/sample_fields.hpp).
using StampedSample = psplab::StampedSample;
static_assert(std::is_same_v<decltype(StampedSample::robot), RobotId>);

/// What copy_since() found.
struct RingRead {
  std::size_t copied = 0;      ///< samples appended to `out`
  std::int64_t next_step = 0;  ///< the step to ask for next time (one past the last copied, or `since`)
  std::size_t missed = 0;      ///< samples asked for that were already overwritten (reader fell behind)
  /// The run the copied samples belong to: 1, 2, … with every begin_run(); 0 when there is no run
  /// (a ring before its first run, or an unknown robot). A reader that sees it change knows the
  /// steps restarted (a reset, a loaded scenario, another ghost in the slot).
  std::uint64_t run = 0;
};

class SampleRing {
 public:
  /// `capacity`: a power of two ≥ 2, the number of samples held.
  explicit SampleRing(std::size_t capacity);

  std::size_t capacity() const { return mask_ + 1; }

  // --- writer (one thread) ---
  /// Starts a run: the next push() is step `first_step` of robot `robot`, the steps after it follow
  /// one per push (a reset or a new ghost starts a new run; older samples become unreachable).
  void begin_run(RobotId robot, std::int64_t first_step);
  /// Publishes one sample (its step must be the run's next step). Wait-free, no allocation.
  void push(const Sample& sample, std::int64_t wall_ns);

  // --- readers (any thread, lock-free) ---
  /// The newest sample of the current run, if any.
  std::optional<StampedSample> latest() const;
  /// Appends to `out` the current run's samples with step ≥ `since`, oldest first, at most `max`
  /// (the vector grows as needed: readers may allocate).
  RingRead copy_since(std::int64_t since, std::vector<StampedSample>& out, std::size_t max) const;
  /// The robot of the current run.
  RobotId robot() const { return robot_.load(std::memory_order_acquire); }

 private:
  /// A StampedSample's bytes as words (its members are numbers and Eigen's fixed-size vectors,
  /// whose coefficients are stored inline: the bytes are the value).
  static constexpr std::size_t kWords = sizeof(StampedSample) / sizeof(std::uint64_t);
  static_assert(sizeof(StampedSample) % sizeof(std::uint64_t) == 0 && std::is_standard_layout_v<StampedSample>);
  struct Slot {
    std::atomic<std::uint64_t> seq{0};  ///< 2·(index+1) when slot holds publication `index`; odd while written
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };
  /// Copies slot of publication `index` if it still holds it; false if overwritten meanwhile.
  bool read_slot(std::uint64_t index, StampedSample& out) const;

  std::unique_ptr<Slot[]> slots_;
  std::size_t mask_;
  std::atomic<std::uint64_t> published_{0};  ///< publications so far (all runs)
  /// Publication index of the current run's step 0 (may be "negative" modulo 2^64 for a ghost
  /// that starts at step k: run_base_ = published − k).
  std::atomic<std::uint64_t> run_base_{0};
  std::atomic<std::uint64_t> run_start_{0};  ///< first publication index of the current run
  std::atomic<RobotId> robot_{kMainRobot};
  /// Seqlock over run_base_, run_start_ and robot_: 2·run when settled, odd while begin_run() changes them.
  std::atomic<std::uint64_t> run_seq_{0};
};

}  // namespace psplab::live
