#include "server/net/stream_router.hpp"

#include <algorithm>

#include "server/net/api_error.hpp"
#include "server/net/session_endpoint.hpp"

namespace psplab::net {
namespace {

bool wants_class(const HttpRequest& request) { return request.path != "/foxglove" && request.query.contains("class"); }

std::string session_of(const HttpRequest& request) {
  const auto it = request.query.find("session");
  return it == request.query.end() ? std::string() : it->second;
}

}  // namespace

StreamRouter::Target StreamRouter::target(const std::string& id, const HttpRequest& request) const {
  const auto member = classroom_.find(id.empty() ? classroom::kMainSessionId : std::string_view(id));
  if (!member || !member->attachment) return {};
  auto* endpoint = static_cast<SessionEndpoint*>(member->attachment);
  if (request.path == "/foxglove") return {&endpoint->foxglove(), member->keep};
  return {&endpoint->hub(), member->keep};
}

std::string StreamRouter::student_of(const HttpRequest& request) const {
  std::optional<std::string_view> token = classroom::bearer_token(request.authorization);
  if (const auto it = request.query.find("token"); it != request.query.end()) token = it->second;
  const classroom::Caller caller = classroom_.identify(token);
  return caller.kind == classroom::Caller::Kind::student ? caller.session : std::string();
}

std::optional<HttpResponse> StreamRouter::check_upgrade(const HttpRequest& request) {
  if (const std::string student = student_of(request); !student.empty()) {
    const std::lock_guard lock(mutex_);
    const auto it = student_sockets_.find(student);
    if (it != student_sockets_.end() && it->second >= kMaxStudentSockets)
      return error_response(429, "too_many_sockets",
                            "a student token holds at most " + std::to_string(kMaxStudentSockets) +
                                " sockets at once; close one (another tab, an old page) first",
                            "query.token");
  }
  if (wants_class(request)) {
    if (request.query.at("class") != "1")
      return error_response(400, "invalid_field", "must be 1 (the class's state)", "query.class");
    return target("", request).hub->check_upgrade(request);  // the main session's host, origin, token rules
  }
  const Target found = target(session_of(request), request);
  if (!found.hub)
    return error_response(404, "not_found", "no session with id '" + session_of(request) + "'", "query.session");
  return found.hub->check_upgrade(request);
}

std::uint64_t StreamRouter::join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) {
  Target found = target(session_of(upgrade), upgrade);
  std::uint64_t id = 0;
  {
    const std::lock_guard lock(mutex_);
    id = next_id_++;
    if (wants_class(upgrade)) {
      class_sockets_[id] = sink;
      class_due_ = {};  // the class's state at once
      return id;
    }
  }
  if (!found.hub) {  // removed since the upgrade was checked
    sink->close(1001, "the session was removed");
    return id;
  }
  const std::uint64_t hub_id = found.hub->join(std::move(sink), upgrade);
  std::string student = student_of(upgrade);
  const std::lock_guard lock(mutex_);
  if (!student.empty()) ++student_sockets_[student];
  sockets_[id] = {std::move(found), hub_id, std::move(student)};
  return id;
}

std::optional<StreamRouter::Socket> StreamRouter::find(std::uint64_t id) {
  const std::lock_guard lock(mutex_);
  const auto it = sockets_.find(id);
  if (it == sockets_.end()) return std::nullopt;
  return it->second;
}

void StreamRouter::receive(std::uint64_t id, std::string text) {
  if (const auto s = find(id)) s->target.hub->receive(s->hub_id, std::move(text));
}

void StreamRouter::leave(std::uint64_t id) {
  std::optional<Socket> s;
  {
    const std::lock_guard lock(mutex_);
    if (class_sockets_.erase(id) > 0) return;
    const auto it = sockets_.find(id);
    if (it == sockets_.end()) return;
    s = std::move(it->second);
    sockets_.erase(it);
    if (const auto n = student_sockets_.find(s->student); n != student_sockets_.end() && --n->second == 0)
      student_sockets_.erase(n);
  }
  s->target.hub->leave(s->hub_id);
}

void StreamRouter::send_class() {
  std::vector<std::shared_ptr<StreamSink>> sinks;
  {
    const std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (class_sockets_.empty() || now < class_due_) return;
    class_due_ = now + kClassPeriod;
    for (const auto& [id, sink] : class_sockets_)
      if (auto s = sink.lock()) sinks.push_back(std::move(s));
  }
  if (sinks.empty()) return;
  const auto text = std::make_shared<const std::string>(classroom_.class_message());  // one buffer for all
  for (const auto& sink : sinks) sink->send({text, OutboundMessage::Kind::state, false});
}

std::chrono::steady_clock::duration StreamRouter::tick() {
  send_class();
  std::chrono::steady_clock::duration next = kClassPeriod;
  for (const classroom::Classroom::Attached& a : classroom_.attachments()) {
    auto* endpoint = static_cast<SessionEndpoint*>(a.attachment);
    next = std::min({next, endpoint->hub().tick(), endpoint->foxglove().tick()});
  }
  return next;
}

}  // namespace psplab::net
