#pragma once
// The one StreamService the transport sees: /ws goes to the main session's hub, /ws?session={id}
// to that student session's (its SessionEndpoint), /foxglove?session={id} to its Foxglove hub; the
// router keeps which hub each socket is on.
// /ws?class=1 is the teacher's view: one socket for the whole class, a "class" message (the list of
// sessions with their tool paths, Classroom::class_message) every kClassPeriod.
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "server/classroom/classroom.hpp"
#include "server/net/services.hpp"
#include "server/net/stream_hub.hpp"

namespace psplab::net {

/// How often a class socket gets the class's state.
inline constexpr std::chrono::milliseconds kClassPeriod{500};
/// Sockets one student token may hold at once (a dashboard, a reload, a phone): a class behind one
/// address is counted per student, not per address (docs/protocol.md, "Limits").
inline constexpr std::size_t kMaxStudentSockets = 4;

class StreamRouter final : public StreamService {
 public:
  explicit StreamRouter(classroom::Classroom& classroom) : classroom_(classroom) {}

  /// 404 for an unknown ?session=, 429 for a student token that holds kMaxStudentSockets, else the
  /// hub's own checks.
  std::optional<HttpResponse> check_upgrade(const HttpRequest& request) override;
  std::uint64_t join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) override;
  void receive(std::uint64_t id, std::string text) override;
  void leave(std::uint64_t id) override;
  /// Every hub's tick; the soonest next one.
  std::chrono::steady_clock::duration tick() override;

 private:
  /// A session's hub and what keeps it alive while a socket uses it.
  struct Target {
    StreamService* hub = nullptr;
    std::shared_ptr<const void> keep;
  };
  /// The hub of session `id` ("" or "main": the main session's) for `request`'s path (/ws or
  /// /foxglove); a null hub when there is none.
  Target target(const std::string& id, const HttpRequest& request) const;
  struct Socket {
    Target target;
    std::uint64_t hub_id = 0;
    std::string student;  ///< the student session whose token it presented, "" for another caller
  };
  /// The student session whose token `request` presents (?token= or Authorization), "" if none.
  std::string student_of(const HttpRequest& request) const;
  std::optional<Socket> find(std::uint64_t id);
  void send_class();

  classroom::Classroom& classroom_;
  std::mutex mutex_;
  std::unordered_map<std::uint64_t, Socket> sockets_;
  std::unordered_map<std::uint64_t, std::weak_ptr<StreamSink>> class_sockets_;
  std::unordered_map<std::string, std::size_t> student_sockets_;  ///< open sockets per student session
  std::chrono::steady_clock::time_point class_due_{};
  std::uint64_t next_id_ = 1;
};

}  // namespace psplab::net
