#include "server/net/session_endpoint.hpp"

#include "server/net/router.hpp"

namespace psplab::net {

HubAccess hub_access(const EndpointContext& context, std::string id) {
  classroom::Classroom& cls = context.classroom;
  const classroom::AccessPolicy& access = context.access;
  return {access.token().has_value(), [&cls, &access, id = std::move(id)](std::string_view token) -> std::string_view {
            if (access.writes_open()) return "";
            if (token.empty()) return "missing";
            const classroom::Caller caller = cls.identify(token);
            const bool writes = caller.kind == classroom::Caller::Kind::teacher ||
                                (caller.kind == classroom::Caller::Kind::student && caller.session == id);
            return writes ? std::string_view{} : std::string_view{"invalid"};
          }};
}

SessionEndpoint::SessionEndpoint(const EndpointContext& context, std::string id, live::LiveSession& session)
    : commands_(context.site, id),
      hub_(session, hub_access(context, id), context.origins, commands_, context.metrics, context.log),
      foxglove_(id, session, hub_access(context, id), context.origins, commands_, context.log) {}

void SessionEndpoint::Commands::handle(HttpRequest request, std::function<void(HttpResponse)> done) {
  request.path = normalise_path(request.path);
  const std::string_view path = request.path;
  const bool api = path == kApiPrefix || path.starts_with(std::string(kApiPrefix) + "/");
  if (api && id_ != classroom::kMainSessionId)
    request.path = std::string(kApiPrefix) + "/sessions/" + id_ + std::string(path.substr(kApiPrefix.size()));
  site_.handle(std::move(request), std::move(done));
}

classroom::Attach attach_endpoints(const EndpointContext& context) {
  return [&context](const std::string& id, live::LiveSession& session) -> std::shared_ptr<classroom::Attachment> {
    auto endpoint = std::make_shared<SessionEndpoint>(context, id, session);
    session.set_event_handler([e = endpoint.get()](const live::Event& event) { e->publish(event); });
    return endpoint;
  };
}

}  // namespace psplab::net
