#pragma once
// Internal to the Beast transport (included only by http_server.cpp and ws_session.cpp, the two
// translation units that compile Beast): the connection registry and the WebSocket session start.
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "server/net/services.hpp"

namespace psplab::net {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

/// An open connection the server can end when it stops.
class Connection {
 public:
  virtual ~Connection() = default;
  /// Ends the connection from any thread (a WebSocket gets a close frame first).
  virtual void shutdown() = 0;
};

/// The open connections: counted for the client limit, ended on stop. Thread-safe.
class ConnectionRegistry {
 public:
  /// Adds `c`; false when the server is stopping (the caller then drops the connection).
  bool add(const std::shared_ptr<Connection>& c);
  void remove(const Connection* c);
  std::size_t size() const;
  /// Refuses new connections and shuts every open one down.
  void shutdown_all();

 private:
  mutable std::mutex mutex_;
  bool stopping_ = false;
  std::unordered_map<const Connection*, std::weak_ptr<Connection>> open_;
};

/// What every connection shares.
struct TransportContext {
  ServerServices services;
  ConnectionRegistry registry;
};

/// Takes over `stream` for a WebSocket session: completes the handshake of `request` (an
/// upgrade to /ws that StreamService::check_upgrade accepted; `parsed` is its decoded form).
void start_ws_session(beast::tcp_stream stream, http::request<http::string_body> request, HttpRequest parsed,
                      TransportContext& context);

}  // namespace psplab::net
