#pragma once
// What the Beast transport (http_server.cpp, ws_session.cpp) asks of the rest of the server:
// an HTTP handler, a stream service for WebSocket clients, counters, a log and the limits. All
// Beast-free, so routes and the stream hub compile fast and are tested without sockets.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/net/http_message.hpp"
#include "server/net/metrics.hpp"
#include "server/net/outbound_queue.hpp"
#include "server/net/proxy_trust.hpp"

namespace psplab::net {

/// Connection limits (docs/protocol.md, "Limits") and socket timeouts.
struct ServerLimits {
  std::size_t max_body = 1u << 20;  ///< [bytes] request body; larger → 413
  /// Open connections (HTTP + WebSocket). At the limit the oldest idle connection is closed to admit a new
  /// one; with none idle, 503 and close.
  std::size_t max_clients = 256;
  std::size_t max_clients_per_address = 128;  ///< open connections from one remote address; the same at the limit
  std::size_t max_ws_message = 64u << 10;     ///< [bytes] one incoming WebSocket message; larger → close 1009
  std::size_t max_waiting_states = 2;         ///< state frames waiting behind the one being written, per client
  std::size_t max_backlog = 1024;             ///< events + replies waiting per client; more → the client is closed
  std::chrono::seconds idle_timeout{30};  ///< WebSocket: no frame from the peer for this long → closed (pinged at half)
  std::chrono::seconds http_timeout{30};    ///< HTTP: a kept-alive connection waits this long for the next request;
                                            ///< a body must arrive, and a response be written, within it
  std::chrono::seconds header_timeout{10};  ///< HTTP: a request header must arrive completely within this
};

/// Answers HTTP requests; done() may be called later and from any thread, exactly once.
class HttpHandler {
 public:
  virtual ~HttpHandler() = default;
  virtual void handle(HttpRequest request, std::function<void(HttpResponse)> done) = 0;
};

/// The transport side of one WebSocket client, implemented by the Beast session. Thread-safe.
class StreamSink {
 public:
  virtual ~StreamSink() = default;
  /// Queues a message (posted to the session's strand; state frames may be dropped there).
  virtual void send(OutboundMessage message) = 0;
  /// Sends a close frame with `code` (RFC 6455) and `reason`, then ends the session.
  virtual void close(std::uint16_t code, std::string reason) = 0;
};

/// Closes the socket of every client of `clients` (a map of id → a client with a weak_ptr `sink`)
/// with `code` and `reason`, the sinks taken under `mutex` and closed outside it (leave() follows
/// from the transport).
template <class Clients>
void close_clients(std::mutex& mutex, const Clients& clients, std::uint16_t code, const std::string& reason) {
  std::vector<std::shared_ptr<StreamSink>> sinks;
  {
    const std::lock_guard lock(mutex);
    for (const auto& [id, c] : clients)
      if (auto sink = c.sink.lock()) sinks.push_back(std::move(sink));
  }
  for (const auto& sink : sinks) sink->close(code, reason);
}

/// The WebSocket side of the application: hello, subscriptions, frames, events, commands.
class StreamService {
 public:
  virtual ~StreamService() = default;
  /// Checks an upgrade request to /ws before the handshake: an error response refuses it.
  virtual std::optional<HttpResponse> check_upgrade(const HttpRequest& request) = 0;
  /// A client whose handshake succeeded; sends it the hello. Returns its id.
  virtual std::uint64_t join(std::shared_ptr<StreamSink> sink, const HttpRequest& upgrade) = 0;
  /// One text message from client `id`.
  virtual void receive(std::uint64_t id, std::string text) = 0;
  /// Client `id` is gone.
  virtual void leave(std::uint64_t id) = 0;
  /// Called by the transport's timer: sends what is due, returns how long until the next call.
  virtual std::chrono::steady_clock::duration tick() = 0;
};

/// Everything the transport needs, owned by the caller and alive while the server runs.
struct ServerServices {
  HttpHandler& http;
  StreamService& stream;
  NetMetrics& metrics;
  ServerLimits limits;
  std::function<void(const std::string&)> log;  ///< one line to the server log
  ProxyTrust proxies;                           ///< --trusted-proxy: whose forwarded headers name the client
};

}  // namespace psplab::net
