// One WebSocket client (Beast's websocket chat-multi pattern plus a queue limit): the session
// runs on its own strand, has one write in flight, and its OutboundQueue drops stale state frames.
#include <boost/asio/post.hpp>

#include "server/net/foxglove_protocol.hpp"
#include "server/net/transport.hpp"

namespace psplab::net {
namespace {

class WsSession final : public StreamSink, public Connection, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(beast::tcp_stream stream, HttpRequest upgrade, TransportContext& context)
      : ws_(std::move(stream)),
        context_(context),
        upgrade_(std::move(upgrade)),
        queue_(context.services.limits.max_waiting_states, context.services.limits.max_backlog) {}

  ~WsSession() override { context_.registry.remove(this); }

  void start(http::request<http::string_body> request) {
    if (!context_.registry.add(shared_from_this(), upgrade_.client_key)) return;
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream has its own timeouts
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = std::chrono::seconds(10);
    timeouts.idle_timeout = context_.services.limits.idle_timeout;
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.read_message_max(context_.services.limits.max_ws_message);
    std::string protocol;  // the subprotocol answered (/foxglove's), none for /ws
    if (upgrade_.path == "/foxglove") protocol = foxglove::choose_subprotocol(upgrade_.websocket_protocol);
    ws_.set_option(websocket::stream_base::decorator([protocol = std::move(protocol)](websocket::response_type& res) {
      res.set(http::field::server, "psplab");
      if (!protocol.empty()) res.set(http::field::sec_websocket_protocol, protocol);
    }));
    ws_.async_accept(request, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  void send(OutboundMessage message) override {
    asio::post(ws_.get_executor(),
               [self = shared_from_this(), m = std::move(message)]() mutable { self->on_send(std::move(m)); });
  }

  void close(std::uint16_t code, std::string reason) override {
    asio::post(ws_.get_executor(),
               [self = shared_from_this(), code, r = std::move(reason)] { self->do_close(code, r); });
  }

  void shutdown() override { close(websocket::close_code::going_away, "server shutting down"); }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    NetMetrics& m = context_.services.metrics;
    m.ws_clients.fetch_add(1);
    m.ws_connects.fetch_add(1);
    id_ = context_.services.stream.join(shared_from_this(), upgrade_);
    joined_ = true;
    do_read();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return finish(ec);
    if (!ws_.got_text()) {
      buffer_.consume(buffer_.size());
      context_.services.stream.receive(id_, {});  // an empty text is refused as malformed, with a reply
    } else {
      std::string text = beast::buffers_to_string(buffer_.data());
      buffer_.consume(buffer_.size());
      context_.services.stream.receive(id_, std::move(text));
    }
    do_read();
  }

  /// The read loop ended (close frame, timeout, error, oversize message): the client is gone.
  void finish(beast::error_code ec) {
    if (!joined_) return;
    joined_ = false;
    context_.services.metrics.ws_clients.fetch_sub(1);
    context_.services.stream.leave(id_);
    if (ec == websocket::error::message_too_big)
      context_.services.log("ws client " + std::to_string(id_) + " closed: message over the size limit");
    else if (ec == beast::error::timeout)
      context_.services.log("ws client " + std::to_string(id_) + " closed: idle timeout");
  }

  void on_send(OutboundMessage message) {
    if (closing_ || !joined_) return;
    const OutboundQueue::PushResult r = queue_.push(std::move(message));
    if (r.dropped) context_.services.metrics.frames_dropped.fetch_add(r.dropped);
    if (r.overflow) {
      context_.services.metrics.slow_clients_closed.fetch_add(1);
      context_.services.log("ws client " + std::to_string(id_) + " closed: too slow (event backlog full)");
      return do_close(websocket::close_code::policy_error, "too slow: event backlog full");
    }
    if (r.start_write) do_write();
  }

  void do_write() {
    const OutboundMessage& m = queue_.front();
    ws_.binary(m.binary);
    ws_.async_write(asio::buffer(*m.payload), beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t bytes) {
    if (ec) return;  // the read loop sees the same failure and ends the session
    NetMetrics& m = context_.services.metrics;
    m.bytes_sent.fetch_add(bytes);
    (queue_.front().kind == OutboundMessage::Kind::state ? m.frames_sent : m.events_sent).fetch_add(1);
    if (queue_.pop()) do_write();
  }

  void do_close(std::uint16_t code, const std::string& reason) {
    if (closing_) return;
    closing_ = true;
    ws_.async_close(websocket::close_reason(static_cast<websocket::close_code>(code), reason),
                    [self = shared_from_this()](beast::error_code) {});
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  TransportContext& context_;
  HttpRequest upgrade_;
  OutboundQueue queue_;
  std::uint64_t id_ = 0;
  bool joined_ = false;   ///< between join() and leave()
  bool closing_ = false;  ///< a close frame is on its way; nothing more is queued
};

}  // namespace

void start_ws_session(beast::tcp_stream stream, http::request<http::string_body> request, HttpRequest parsed,
                      TransportContext& context) {
  std::make_shared<WsSession>(std::move(stream), std::move(parsed), context)->start(std::move(request));
}

}  // namespace psplab::net
