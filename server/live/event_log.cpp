#include "server/live/event_log.hpp"

#include <algorithm>

namespace psplab::live {

EventLog::EventLog(std::size_t capacity) : ring_(capacity) {}

void EventLog::append(const Event& event) {
  std::lock_guard lock(mutex_);
  ring_[(event.seq - 1) % ring_.size()] = event;
  last_seq_ = event.seq;
}

EventBatch EventLog::since(std::uint64_t seq, std::size_t max) const {
  EventBatch b;
  std::lock_guard lock(mutex_);
  const std::uint64_t capacity = ring_.size();
  const std::uint64_t oldest = last_seq_ >= capacity ? last_seq_ - capacity + 1 : 1;
  seq = std::max<std::uint64_t>(seq, 1);
  if (seq > last_seq_ + 1) {
    b.reset = true;
    b.next_seq = last_seq_ + 1;
    return b;
  }
  if (seq < oldest) {
    b.missed = oldest - seq;
    seq = oldest;
  }
  for (; seq <= last_seq_ && b.events.size() < max; ++seq) b.events.push_back(ring_[(seq - 1) % capacity]);
  b.next_seq = seq;
  return b;
}

std::uint64_t EventLog::last_seq() const {
  std::lock_guard lock(mutex_);
  return last_seq_;
}

}  // namespace psplab::live
