#pragma once
// A queue of compute times (whole nanoseconds, one per step) in 2 bytes each: a session's past
// keeps 600 s of them per robot (session_past.hpp), and a step's compute time is nearly always
// below 65 µs. A larger one is kept beside, by its position, exactly: what comes out is what went in.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

namespace psplab::live {

class CompactTicks {
 public:
  std::size_t size() const { return small_.size(); }
  bool empty() const { return small_.empty(); }
  /// [bytes] held (the elements, not the deques' spare room).
  std::size_t bytes() const {
    return small_.size() * sizeof(std::uint16_t) + large_.size() * sizeof(std::pair<std::uint64_t, std::uint32_t>);
  }

  void push_back(std::uint32_t ticks);
  void pop_front();
  void clear();
  /// The values at positions [from, to) (0 is the front), in order.
  std::vector<std::uint32_t> copy(std::size_t from, std::size_t to) const;

 private:
  /// In small_: the value is in large_ (values ≥ kEscape go there).
  static constexpr std::uint16_t kEscape = 0xFFFF;
  std::deque<std::uint16_t> small_;
  /// (position counted since the queue was made, value) of each value ≥ kEscape, oldest first.
  std::deque<std::pair<std::uint64_t, std::uint32_t>> large_;
  std::uint64_t front_ = 0;  ///< the position of small_.front() counted since the queue was made
};

}  // namespace psplab::live
