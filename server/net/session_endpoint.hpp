#pragma once
// What the transport attaches to each session of the class (classroom::Attachment): its socket hub
// (/ws) and its Foxglove hub (/foxglove),
// whose socket commands ({"method", "path", "body"}) go to the site as that session's own REST
// routes (/api/v1/sim/pause on a student's socket is /api/v1/sessions/{id}/sim/pause), so that a
// socket command meets the same router and the same rights as a request. Beast-free.
#include <functional>
#include <memory>
#include <string>

#include "server/classroom/classroom.hpp"
#include "server/net/foxglove_hub.hpp"
#include "server/net/metrics.hpp"
#include "server/net/origin_policy.hpp"
#include "server/net/services.hpp"
#include "server/net/stream_hub.hpp"

namespace psplab::net {

/// What every session's endpoint needs; everything outlives the endpoints.
struct EndpointContext {
  classroom::Classroom& classroom;
  const classroom::AccessPolicy& access;  ///< the server's write rule
  const OriginPolicy& origins;
  HttpHandler& site;  ///< answers the socket commands
  NetMetrics& metrics;
  std::function<void(const std::string&)> log;
};

class SessionEndpoint final : public classroom::Attachment {
 public:
  /// The endpoint of session `id` ("main" or a student's).
  SessionEndpoint(const EndpointContext& context, std::string id, live::LiveSession& session);
  StreamHub& hub() { return hub_; }
  FoxgloveHub& foxglove() { return foxglove_; }
  std::size_t clients() override { return hub_.client_count() + foxglove_.client_count(); }
  void close(const std::string& reason) override {
    hub_.close_all(1001, reason);
    foxglove_.close_all(1001, reason);
  }
  /// An event of the session to both hubs.
  void publish(const live::Event& event) {
    hub_.publish(event);
    foxglove_.publish(event);
  }

 private:
  /// A socket command's path as the session's own route.
  class Commands final : public HttpHandler {
   public:
    Commands(HttpHandler& site, std::string id) : site_(site), id_(std::move(id)) {}
    void handle(HttpRequest request, std::function<void(HttpResponse)> done) override;

   private:
    HttpHandler& site_;
    std::string id_;
  };
  Commands commands_;
  StreamHub hub_;
  FoxgloveHub foxglove_;
};

/// The classroom's Attach: a student session's endpoint, its events published to its hub.
classroom::Attach attach_endpoints(const EndpointContext& context);

/// The hub rule of session `id`: the teacher's token writes it, a student's token its own session;
/// anything does while writes are open.
HubAccess hub_access(const EndpointContext& context, std::string id);

}  // namespace psplab::net
