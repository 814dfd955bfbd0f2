#pragma once
// A bounded lock-free multi-producer multi-consumer queue (D. Vyukov's array queue: one sequence
// number per cell). try_push / try_pop never block and never allocate; all memory is allocated in
// the constructor. The simulation thread uses it for incoming commands (many client threads push)
// and for outgoing replies and events (one consumer, the worker).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

namespace psplab::live {

template <class T>
class BoundedQueue {
 public:
  /// `capacity`: a power of two ≥ 2.
  explicit BoundedQueue(std::size_t capacity) : cells_(new Cell[capacity]), mask_(capacity - 1) {
    if (capacity < 2 || (capacity & mask_) != 0)
      throw std::invalid_argument("queue capacity must be a power of two ≥ 2");
    for (std::size_t i = 0; i < capacity; ++i) cells_[i].seq.store(i, std::memory_order_relaxed);
  }

  std::size_t capacity() const { return mask_ + 1; }

  /// Moves `value` in; false (and `value` untouched) if the queue is full.
  bool try_push(T& value) {
    std::size_t pos = tail_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos & mask_];
      const std::size_t seq = cell.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::intptr_t>(seq) - static_cast<std::intptr_t>(pos);
      if (diff == 0) {
        if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          cell.value = std::move(value);
          cell.seq.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // full
      } else {
        pos = tail_.load(std::memory_order_relaxed);
      }
    }
  }
  bool try_push(T&& value) { return try_push(value); }

  /// Moves the oldest value into `out`; false if the queue is empty.
  bool try_pop(T& out) {
    std::size_t pos = head_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos & mask_];
      const std::size_t seq = cell.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::intptr_t>(seq) - static_cast<std::intptr_t>(pos + 1);
      if (diff == 0) {
        if (head_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          out = std::move(cell.value);
          cell.seq.store(pos + mask_ + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // empty
      } else {
        pos = head_.load(std::memory_order_relaxed);
      }
    }
  }

  /// True when the next try_pop would find a value (for the one consumer; a hint for anyone else).
  bool has_item() const {
    const std::size_t pos = head_.load(std::memory_order_relaxed);
    return cells_[pos & mask_].seq.load(std::memory_order_acquire) == pos + 1;
  }

  /// Free cells now (exact only while no one pushes or pops; a hint otherwise).
  std::size_t free_cells() const {
    const std::size_t used = tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
    return used >= capacity() ? 0 : capacity() - used;
  }

 private:
  struct Cell {
    std::atomic<std::size_t> seq;
    T value;
  };
  std::unique_ptr<Cell[]> cells_;
  std::size_t mask_;
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::size_t> head_{0};
};

}  // namespace psplab::live
