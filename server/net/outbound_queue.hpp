#pragma once
// What one WebSocket client still has to be sent (docs/protocol.md, "WebSocket"): state frames
// are latest-value (a bounded number wait; a newer frame pushes the oldest waiting one out),
// events and replies are never dropped but their backlog is bounded too: a client that lets it
// overflow is too slow to follow and gets closed. A state frame on a lane (/foxglove's channels)
// waits only behind the one in flight: a newer frame of its lane takes its place. Not
// thread-safe: each session touches it only on its strand.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace psplab::net {

/// One message to write: a shared immutable buffer (the same one for every client of a group).
struct OutboundMessage {
  enum class Kind { state, event, reply };
  std::shared_ptr<const std::string> payload;
  Kind kind = Kind::event;
  bool binary = false;     ///< a binary WebSocket message (else text)
  std::uint32_t lane = 0;  ///< state frames: 0 shares max_waiting_states; else at most one waits per lane
};

/// The per-client send queue; front() is the message being written (one write in flight).
class OutboundQueue {
 public:
  /// `max_waiting_states`: state frames allowed to wait behind the one in flight;
  /// `max_backlog`: events + replies allowed to wait.
  OutboundQueue(std::size_t max_waiting_states, std::size_t max_backlog)
      : max_states_(max_waiting_states), max_backlog_(max_backlog) {}

  /// What push() did.
  struct PushResult {
    bool start_write = false;  ///< the queue was idle: the caller starts writing front()
    std::size_t dropped = 0;   ///< state frames dropped to make room
    bool overflow = false;     ///< the event backlog is full: the client must be closed
  };
  PushResult push(OutboundMessage message);
  /// The message being written. Precondition: !empty().
  const OutboundMessage& front() const { return queue_.front(); }
  /// Ends the write of front(); returns true when another message waits.
  bool pop();
  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }

 private:
  std::size_t max_states_;
  std::size_t max_backlog_;
  std::size_t waiting_states_ = 0;  ///< state frames in the queue, not counting front()
  std::size_t backlog_ = 0;         ///< events and replies in the queue, not counting front()
  std::deque<OutboundMessage> queue_;
};

}  // namespace psplab::net
