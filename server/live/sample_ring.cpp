#include "server/live/sample_ring.hpp"

#include <cstring>
#include <stdexcept>

namespace psplab::live {

SampleRing::SampleRing(std::size_t capacity) : slots_(new Slot[capacity]), mask_(capacity - 1) {
  if (capacity < 2 || (capacity & mask_) != 0)
    throw std::invalid_argument("sample ring capacity must be a power of two ≥ 2");
}

void SampleRing::begin_run(RobotId robot, std::int64_t first_step) {
  const std::uint64_t published = published_.load(std::memory_order_relaxed);
  const std::uint64_t seq = run_seq_.load(std::memory_order_relaxed);
  run_seq_.store(seq + 1, std::memory_order_relaxed);  // odd: the run is changing (before the release stores)
  robot_.store(robot, std::memory_order_release);
  run_start_.store(published, std::memory_order_release);
  run_base_.store(published - static_cast<std::uint64_t>(first_step), std::memory_order_release);
  run_seq_.store(seq + 2, std::memory_order_release);
}

void SampleRing::push(const Sample& sample, std::int64_t wall_ns) {
  const std::uint64_t index = published_.load(std::memory_order_relaxed);
  StampedSample value;
  value.robot = robot_.load(std::memory_order_relaxed);
  value.wall_ns = wall_ns;
  value.sample = sample;
  std::uint64_t bytes[kWords];
  std::memcpy(bytes, &value, sizeof value);
  Slot& slot = slots_[index & mask_];
  slot.seq.store(2 * index + 1, std::memory_order_relaxed);  // odd: being written
  // release: a reader whose load sees a word of this sample also sees the odd sequence number
  for (std::size_t k = 0; k < kWords; ++k) slot.words[k].store(bytes[k], std::memory_order_release);
  slot.seq.store(2 * index + 2, std::memory_order_release);
  published_.store(index + 1, std::memory_order_release);
}

bool SampleRing::read_slot(std::uint64_t index, StampedSample& out) const {
  const Slot& slot = slots_[index & mask_];
  const std::uint64_t before = slot.seq.load(std::memory_order_acquire);
  if (before != 2 * index + 2) return false;
  std::uint64_t bytes[kWords];
  // acquire: a word of a later sample brings its odd sequence number with it, so the check below fails
  for (std::size_t k = 0; k < kWords; ++k) bytes[k] = slot.words[k].load(std::memory_order_acquire);
  if (slot.seq.load(std::memory_order_relaxed) != before) return false;
  std::memcpy(static_cast<void*>(&out), bytes, sizeof out);
  return true;
}

std::optional<StampedSample> SampleRing::latest() const {
  for (;;) {
    const std::uint64_t published = published_.load(std::memory_order_acquire);
    if (published == run_start_.load(std::memory_order_acquire)) return std::nullopt;
    StampedSample s;
    if (read_slot(published - 1, s)) return s;
  }
}

RingRead SampleRing::copy_since(std::int64_t since, std::vector<StampedSample>& out, std::size_t max) const {
  RingRead r;
  r.next_step = since;
  // One run's bounds: publications in [start, published) all belong to the run numbered seq / 2.
  std::uint64_t seq = 0, published = 0, start = 0, base = 0;
  do {
    seq = run_seq_.load(std::memory_order_acquire);
    published = published_.load(std::memory_order_acquire);
    // acquire: a value of a newer begin_run() brings its odd run_seq_ with it
    start = run_start_.load(std::memory_order_acquire);
    base = run_base_.load(std::memory_order_acquire);
  } while ((seq & 1) != 0 || run_seq_.load(std::memory_order_relaxed) != seq);
  r.run = seq / 2;
  if (published == start) return r;
  // Publication index of step `since`: not before the run's first step, not before what the ring holds.
  std::uint64_t index = base + static_cast<std::uint64_t>(since);
  if (static_cast<std::int64_t>(index - start) < 0) index = start;
  const std::uint64_t oldest_held = published > capacity() ? published - capacity() : 0;
  if (index < oldest_held) {
    r.missed = static_cast<std::size_t>(oldest_held - index);
    index = oldest_held;
  }
  StampedSample s;
  for (; index < published && r.copied < max; ++index) {
    if (!read_slot(index, s)) {  // overwritten while we read: skip ahead to what is still held
      r.missed += 1;
      continue;
    }
    out.push_back(s);
    ++r.copied;
    r.next_step = s.sample.step + 1;
  }
  return r;
}

}  // namespace psplab::live
