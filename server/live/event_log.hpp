#pragma once
// The session's recent events, by sequence number, for clients that join or reconnect late.
#include <cstdint>
#include <mutex>
#include <vector>

#include "server/live/event.hpp"

namespace psplab::live {

/// A ring of the last `capacity` events, written by the worker thread, read by any thread.
class EventLog {
 public:
  explicit EventLog(std::size_t capacity);
  /// Appends `event` (its seq one above the last).
  void append(const Event& event);
  /// Events with seq ≥ `seq`, at most `max`; missed > 0 when older ones left the ring.
  EventBatch since(std::uint64_t seq, std::size_t max) const;
  /// Seq of the newest event, 0 if none yet.
  std::uint64_t last_seq() const;

 private:
  mutable std::mutex mutex_;
  std::vector<Event> ring_;  ///< event seq s at (s - 1) % capacity
  std::uint64_t last_seq_ = 0;
};

}  // namespace psplab::live
