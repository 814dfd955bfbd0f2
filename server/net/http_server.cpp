// The listener and the HTTP sessions (Beast's advanced server pattern): each connection on its
// own strand, one request at a time, body and header limits, upgrades to /ws handed over to
// ws_session.cpp, and a graceful stop on SIGINT/SIGTERM.
#include "server/net/http_server.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "server/net/api_error.hpp"
#include "server/net/transport.hpp"

namespace psplab::net {
namespace {

constexpr std::size_t kHeaderLimit = 16u << 10;  // [bytes] request line + headers
constexpr std::size_t kFirstRead = 4u << 10;     // [bytes] the first read of a kept-alive connection's next request
constexpr std::chrono::seconds kStopGrace{3};

std::string endpoint_text(const tcp::socket& socket) {
  beast::error_code ec;
  const tcp::endpoint remote = socket.remote_endpoint(ec);
  if (ec) return "?";
  return remote.address().to_string() + ":" + std::to_string(remote.port());
}

template <class Field>
std::string header(const http::request<http::string_body>& req, Field f) {
  const auto it = req.find(f);
  return it == req.end() ? std::string{} : std::string(it->value());
}

std::string seconds_text(std::chrono::steady_clock::duration d) {
  return std::to_string(std::chrono::duration_cast<std::chrono::seconds>(d).count()) + " s";
}

/// One HTTP connection. Idle in the registry (evictable at a client limit) while it waits for a
/// request header: from accept, and between kept-alive requests; busy from a complete header to
/// the end of the response. The header has header_timeout to arrive; a kept-alive connection
/// waits http_timeout for the first byte of the next request.
class HttpSession final : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, TransportContext& context)
      : stream_(std::move(socket)), context_(context), client_(endpoint_text(stream_.socket())) {
    context_.services.metrics.http_connections.fetch_add(1);
  }

  ~HttpSession() override {
    context_.registry.remove(this);
    context_.services.metrics.http_connections.fetch_sub(1);
  }

  /// The remote address without the port (the per-address limit and rate limiting count by it).
  std::string address() const { return client_.substr(0, client_.rfind(':')); }

  /// Starts reading the first request (the session was admitted to the registry).
  void start() {
    asio::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

  /// Answers 503 too_many_clients naming the limit (`field`) and closes (the session was not admitted).
  void refuse(std::string field, std::string message) {
    context_.services.log("refused " + client_ + ": " + message);
    asio::dispatch(stream_.get_executor(), [self = shared_from_this(), f = std::move(field), m = std::move(message)] {
      self->reply(error_response(503, "too_many_clients", m, f), 11, false);
    });
  }

  void shutdown() override {
    asio::post(stream_.get_executor(), [self = shared_from_this()] {
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      self->stream_.close();
    });
  }

 private:
  /// A kept-alive connection between requests: waits up to http_timeout for the next one to start.
  void await_request() {
    context_.registry.set_idle(this, true, std::chrono::steady_clock::now());
    if (buffer_.size() > 0) return do_read();  // pipelined: the next request has begun
    stream_.expires_after(context_.services.limits.http_timeout);
    auto on_first_bytes = [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return self->close();
      self->buffer_.commit(n);
      self->do_read();
    };
    stream_.async_read_some(buffer_.prepare(kFirstRead), std::move(on_first_bytes));
  }

  void do_read() {
    parser_.emplace();
    parser_->body_limit(context_.services.limits.max_body);
    parser_->header_limit(kHeaderLimit);
    stream_.expires_after(context_.services.limits.header_timeout);
    http::async_read_header(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&HttpSession::on_read_header, shared_from_this()));
  }

  void on_read_header(beast::error_code ec, std::size_t) {
    if (ec == beast::error::timeout) {
      context_.services.metrics.header_timeouts.fetch_add(1);
      context_.services.log("closed " + client_ + ": request header not complete within " +
                            seconds_text(context_.services.limits.header_timeout));
      return;  // the stream closed the socket; no response
    }
    if (ec) return on_read_error(ec);
    context_.registry.set_idle(this, false, std::chrono::steady_clock::now());
    if (parser_->is_done()) return on_read({}, 0);
    stream_.expires_after(context_.services.limits.http_timeout);
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  /// A request that cannot be read: an error response where one helps, else the connection closes.
  void on_read_error(beast::error_code ec) {
    context_.registry.set_idle(this, false, std::chrono::steady_clock::now());  // answering or closing
    if (ec == http::error::body_limit)
      return reply(
          error_response(
              413, "body_too_large",
              "request body over the limit of " + std::to_string(context_.services.limits.max_body) + " bytes", "body"),
          11, false);
    if (ec == http::error::header_limit)
      return reply(
          error_response(431, "headers_too_large", "request headers over " + std::to_string(kHeaderLimit) + " bytes"),
          11, false);
    if (ec.category() == http::make_error_code(http::error::bad_method).category() &&
        ec != http::error::end_of_stream && ec != http::error::partial_message)
      return reply(error_response(400, "bad_request", "malformed HTTP request: " + ec.message()), 11, false);
    close();
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return on_read_error(ec);

    http::request<http::string_body> req = parser_->release();
    HttpRequest request;
    request.method = std::string(req.method_string());
    request.authorization = header(req, http::field::authorization);
    request.content_type = header(req, http::field::content_type);
    request.host = header(req, http::field::host);
    request.origin = header(req, http::field::origin);
    request.access_control_request_method = header(req, http::field::access_control_request_method);
    request.if_none_match = header(req, http::field::if_none_match);
    request.websocket_protocol = header(req, http::field::sec_websocket_protocol);
    const ProxyTrust::Client from =
        context_.services.proxies.resolve(address(), header(req, http::field::forwarded),
                                          header(req, "X-Forwarded-For"), header(req, "X-Forwarded-Proto"));
    request.client = from.forwarded ? from.address : client_;  // the client behind a trusted proxy
    request.client_key = from.address;
    request.scheme = from.scheme;
    const unsigned version = req.version();
    const bool keep_alive = req.keep_alive();
    if (!parse_target(req.target(), request.path, request.query))
      return reply(
          error_response(400, "bad_target", "the request target must be a path ('/…') with valid %-escapes", "target"),
          version, false);

    if (websocket::is_upgrade(req)) {
      if (request.path != "/ws" && request.path != "/foxglove")
        return reply(error_response(404, "not_found", "the WebSocket endpoints are /ws and /foxglove", "path"), version,
                     false);
      const std::size_t per_address = context_.services.limits.max_clients_per_address;
      if (from.forwarded && context_.registry.size(request.client_key) >= per_address)  // counted as a direct one
        return reply(error_response(503, "too_many_clients",
                                    "per-address client limit " + std::to_string(per_address) + " reached by " +
                                        request.client_key + " (behind the proxy)",
                                    "connections_per_address"),
                     version, false);
      if (auto refusal = context_.services.stream.check_upgrade(request))
        return reply(std::move(*refusal), version, false);
      context_.registry.remove(this);  // the WebSocket session registers itself, never idle
      return start_ws_session(std::move(stream_), std::move(req), std::move(request), context_);
    }
    request.body = std::move(req.body());
    context_.services.http.handle(
        std::move(request), [self = shared_from_this(), version, keep_alive](HttpResponse response) {
          asio::post(self->stream_.get_executor(), [self, version, keep_alive, r = std::move(response)]() mutable {
            self->reply(std::move(r), version, keep_alive);
          });
        });
  }

  void reply(HttpResponse r, unsigned version, bool keep_alive) {
    context_.services.metrics.count_response(r.status);
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(r.status), version);
    res->set(http::field::server, "psplab");
    if (r.status != 304) res->set(http::field::content_type, r.content_type);
    for (const auto& [name, value] : r.headers) res->set(name, value);
    res->keep_alive(keep_alive);
    if (r.head_only) {
      res->content_length(r.body.size());
    } else {
      res->body() = std::move(r.body);
      res->prepare_payload();
    }
    stream_.expires_after(context_.services.limits.http_timeout);
    http::async_write(stream_, *res, [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
      if (ec || !keep_alive) return self->close();
      self->await_request();
    });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  TransportContext& context_;
  std::string client_;
};

}  // namespace

struct HttpServer::Impl {
  Impl(ServerServices services) : context(std::move(services)) {}

  void accept() {
    acceptor.async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed by stop()
      admit(std::make_shared<HttpSession>(std::move(socket), context));
      accept();
    });
  }

  /// Registers a new connection, closing the oldest idle one at a client limit; with none idle
  /// the new one is answered 503 (docs/protocol.md, "Limits").
  void admit(const std::shared_ptr<HttpSession>& session) {
    using Outcome = ConnectionRegistry::Admission::Outcome;
    const std::string address = session->address();
    // A trusted proxy carries many clients: each of them is counted when its request names it.
    const bool capped = !context.services.proxies.trusted(address);
    ConnectionRegistry::Admission a =
        context.registry.admit(session, address, std::chrono::steady_clock::now(), capped);
    const ServerLimits& limits = context.services.limits;
    NetMetrics& metrics = context.services.metrics;
    switch (a.outcome) {
      case Outcome::admitted:
        if (a.evicted) {
          metrics.connections_evicted.fetch_add(1);
          context.services.log("closed an idle connection of " + a.evicted_address + " (idle " +
                               seconds_text(a.evicted_idle) + ") to admit " + address);
          a.evicted->shutdown();
        }
        return session->start();
      case Outcome::over_global:
        metrics.clients_refused.fetch_add(1);
        return session->refuse(
            "connections", "client limit " + std::to_string(limits.max_clients) + " reached and no connection is idle");
      case Outcome::over_address:
        metrics.clients_refused_per_address.fetch_add(1);
        return session->refuse("connections_per_address", "per-address client limit " +
                                                              std::to_string(limits.max_clients_per_address) +
                                                              " reached and no connection of " + address + " is idle");
      case Outcome::stopping: return;  // the session ends with its last reference
    }
  }

  void tick() {
    tick_timer.expires_after(context.services.stream.tick());
    tick_timer.async_wait([this](beast::error_code ec) {
      if (!ec && !stopping) tick();
    });
  }

  void begin_stop() {
    asio::post(ioc, [this] {
      if (stopping.exchange(true)) return;
      beast::error_code ec;
      acceptor.close(ec);
      signals.cancel(ec);
      tick_timer.cancel();
      context.registry.shutdown_all();
      grace_timer.expires_after(kStopGrace);
      grace_timer.async_wait([this](beast::error_code e) {
        if (!e) ioc.stop();
      });
      watch_drain();
    });
  }

  /// ioc.run() until it returns normally: a handler's exception is logged and the thread goes back to
  /// serving (Asio leaves the io_context usable after a handler throws; only that connection is lost).
  void run_guarded() {
    for (;;) {
      try {
        ioc.run();
        return;
      } catch (const std::exception& e) {
        context.services.log("internal error in a connection handler (the server goes on): " + std::string(e.what()));
      } catch (...) {
        context.services.log("internal error in a connection handler (the server goes on): unknown exception");
      }
    }
  }

  /// Stops the loop as soon as every connection is gone (before the grace period ends).
  void watch_drain() {
    if (context.registry.size() == 0) return ioc.stop();
    drain_timer.expires_after(std::chrono::milliseconds(20));
    drain_timer.async_wait([this](beast::error_code ec) {
      if (!ec) watch_drain();
    });
  }

  TransportContext context;  // first: outlives the sessions the io_context still holds when it is destroyed
  asio::io_context ioc;
  tcp::acceptor acceptor{ioc};
  asio::steady_timer tick_timer{ioc};
  asio::steady_timer grace_timer{ioc};
  asio::steady_timer drain_timer{ioc};
  asio::signal_set signals{ioc, SIGINT, SIGTERM};
  std::atomic<bool> stopping{false};
};

HttpServer::HttpServer(const std::string& host, unsigned short port, ServerServices services)
    : impl_(std::make_unique<Impl>(std::move(services))) {
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec) throw std::runtime_error("--host: '" + host + "' is not an IP address");
  const tcp::endpoint endpoint(address, port);
  tcp::acceptor& a = impl_->acceptor;
  a.open(endpoint.protocol(), ec);
  if (!ec) a.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(endpoint, ec);
  if (!ec) a.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " + ec.message());
}

HttpServer::~HttpServer() = default;

unsigned short HttpServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void HttpServer::run(int threads, const std::function<void(int)>& on_signal) {
  impl_->signals.async_wait([this, on_signal](beast::error_code ec, int signal) {
    if (ec) return;
    if (on_signal) on_signal(signal);
    impl_->begin_stop();
  });
  impl_->accept();
  impl_->tick();
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back([this] { impl_->run_guarded(); });
  impl_->run_guarded();
  for (std::thread& t : pool) t.join();
}

void HttpServer::stop() { impl_->begin_stop(); }

}  // namespace psplab::net
