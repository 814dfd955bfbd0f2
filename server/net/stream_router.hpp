#pragma once
// The one StreamService the transport sees: /ws goes to the main session's hub, /ws?session={id}
// to that student session's (its SessionEndpoint); the router keeps which hub each socket is on.
// /ws?class=1 is the teacher's view: one socket for the whole class, a "class" message (the list of
// sessions with their tool paths, Classroom::class_message) every kClassPeriod.
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "server/classroom/classroom.hpp"
#include "server/net/services.hpp"
#include "server/net/stream_hub.hpp"

namespace psplab::net {

/// How often a class socket gets the class's state.
inline constexpr std::chrono::milliseconds kClassPeriod{500};

class StreamRouter final : public StreamService {
 public:
  explicit StreamRouter(classroom::Classroom& classroom) : classroom_(classroom) {}

  /// 404 for an unknown ?session=, else the hub's own checks.
  std::optional<HttpResponse> check_upgrade(const HttpRequest& request) override;
  std::uint64_t join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) override;
  void receive(std::uint64_t id, std::string text) override;
  void leave(std::uint64_t id) override;
  /// Every hub's tick; the soonest next one.
  std::chrono::steady_clock::duration tick() override;

 private:
  /// A session's hub and what keeps it alive while a socket uses it.
  struct Target {
    StreamHub* hub = nullptr;
    std::shared_ptr<const void> keep;
  };
  /// The hub of session `id` ("" or "main": the main session's); a null hub when there is none.
  Target target(const std::string& id) const;
  struct Socket {
    Target target;
    std::uint64_t hub_id = 0;
  };
  std::optional<Socket> find(std::uint64_t id);
  void send_class();

  classroom::Classroom& classroom_;
  std::mutex mutex_;
  std::unordered_map<std::uint64_t, Socket> sockets_;
  std::unordered_map<std::uint64_t, std::weak_ptr<StreamSink>> class_sockets_;
  std::chrono::steady_clock::time_point class_due_{};
  std::uint64_t next_id_ = 1;
};

}  // namespace psplab::net
