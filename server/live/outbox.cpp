#include "server/live/outbox.hpp"

namespace psplab::live {
namespace {

constexpr std::size_t kOverflowCapacity = 4096;  // items that wait when the queue is full

}  // namespace

Outbox::Outbox(std::size_t capacity, LoopCounters& counters) : queue_(capacity), counters_(counters) {
  overflow_.reserve(kOverflowCapacity);
}

void Outbox::flush() {
  while (overflow_head_ < overflow_.size() && queue_.try_push(overflow_[overflow_head_])) {
    ++overflow_head_;
    sent_ = true;
  }
  if (overflow_head_ == overflow_.size()) {
    overflow_.clear();  // keeps the capacity
    overflow_head_ = 0;
  }
}

bool Outbox::has_room(std::size_t n) const {
  return queue_.free_cells() + (overflow_.capacity() - overflow_.size()) >= n;
}

void Outbox::send(OutItem item, bool is_event) {
  flush();
  const bool overflow_full = overflow_.size() == overflow_.capacity();
  if (is_event) {
    if (overflow_full && queue_.free_cells() < 2) {  // nowhere to put it: count it, tell later
      ++lost_;
      counters_.count_event_lost();
      return;
    }
    if (lost_ > 0) {
      OutItem lost;
      lost.kind = EventKind::events_lost;
      lost.step = item.step;
      lost.time = item.time;
      lost.id = lost_;
      lost_ = 0;
      send(std::move(lost), true);
    }
    item.seq = ++seq_;
  }
  if (overflow_.empty() && queue_.try_push(item)) {
    sent_ = true;
    return;
  }
  overflow_.push_back(std::move(item));  // within the reserved capacity (callers check has_room)
}

}  // namespace psplab::live
