#pragma once
// Internal to the Beast transport (included only by http_server.cpp and ws_session.cpp, the two
// translation units that compile Beast): what every connection shares and the WebSocket session start.
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <memory>
#include <utility>

#include "server/net/connection_registry.hpp"
#include "server/net/services.hpp"

namespace psplab::net {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

/// What every connection shares.
struct TransportContext {
  explicit TransportContext(ServerServices s)
      : services(std::move(s)), registry(services.limits.max_clients, services.limits.max_clients_per_address) {}

  ServerServices services;
  ConnectionRegistry registry;
};

/// Takes over `stream` for a WebSocket session: completes the handshake of `request` (an
/// upgrade to /ws that StreamService::check_upgrade accepted; `parsed` is its decoded form).
void start_ws_session(beast::tcp_stream stream, http::request<http::string_body> request, HttpRequest parsed,
                      TransportContext& context);

}  // namespace psplab::net
