#pragma once
// The HTTP + WebSocket server (Boost.Beast over Asio; Beast stays inside http_server.cpp and
// ws_session.cpp). One strand per connection, one write in flight per connection; requests go
// to ServerServices::http, upgrades to /ws to ServerServices::stream.
#include <functional>
#include <memory>
#include <string>

#include "server/net/services.hpp"

namespace psplab::net {

class HttpServer {
 public:
  /// Binds `host`:`port` (port 0: any free port) and starts listening. Throws std::runtime_error
  /// naming the address when it cannot.
  HttpServer(const std::string& host, unsigned short port, ServerServices services);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// The bound port.
  unsigned short port() const;
  /// Serves on `threads` threads (the caller's included) until stop() or SIGINT/SIGTERM, on
  /// which `on_signal(signal)` runs first. Returns when every connection is closed (WebSocket
  /// clients get a close frame "going away") or after a 3 s grace period.
  void run(int threads, const std::function<void(int)>& on_signal);
  /// Starts the graceful stop from any thread.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace psplab::net
