#include "server/net/outbound_queue.hpp"

#include <algorithm>

namespace psplab::net {

OutboundQueue::PushResult OutboundQueue::push(OutboundMessage message) {
  PushResult r;
  if (queue_.empty()) {
    queue_.push_back(std::move(message));
    r.start_write = true;
    return r;
  }
  const auto waiting = [](const OutboundMessage& m) { return m.kind == OutboundMessage::Kind::state; };
  if (message.kind == OutboundMessage::Kind::state && message.lane != 0) {
    const auto same = std::find_if(queue_.begin() + 1, queue_.end(),
                                   [&](const OutboundMessage& m) { return waiting(m) && m.lane == message.lane; });
    if (same != queue_.end()) {
      *same = std::move(message);  // the stale frame of the lane gives way, in its place in the queue
      r.dropped = 1;
      return r;
    }
    ++waiting_states_;
  } else if (message.kind == OutboundMessage::Kind::state) {
    if (max_states_ == 0) {
      r.dropped = 1;
      return r;
    }
    while (waiting_states_ >= max_states_) {  // drop the oldest waiting state frame (never front())
      const auto oldest = std::find_if(queue_.begin() + 1, queue_.end(), waiting);
      queue_.erase(oldest);
      --waiting_states_;
      ++r.dropped;
    }
    ++waiting_states_;
  } else {
    if (backlog_ >= max_backlog_) {
      r.overflow = true;
      return r;
    }
    ++backlog_;
  }
  queue_.push_back(std::move(message));
  return r;
}

bool OutboundQueue::pop() {
  queue_.pop_front();
  if (!queue_.empty()) {  // the new front() is in flight: it no longer counts as waiting
    if (queue_.front().kind == OutboundMessage::Kind::state)
      --waiting_states_;
    else
      --backlog_;
  }
  return !queue_.empty();
}

}  // namespace psplab::net
