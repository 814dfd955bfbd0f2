// `psplab bench-ws`: a load tool of ours for a running `psplab serve` (docs/load.md).
//
//   --mode ws     N WebSocket clients (one io_context, one thread) subscribe to state frames at a
//                 rate; the tool counts the frames each client gets in D seconds against rate × D,
//                 the latency from a sample's production (the steady-clock time the server stamps
//                 on each sample, its wall_ns; same machine, same clock) to its receipt, and bytes/s.
//                 Frames are read with the server's own decoder (server/net/frame_codec.hpp).
//   --mode state  N keep-alive HTTP connections send GET /api/v1/state back to back for D
//                 seconds: requests per second and their latency.
// Both read the server's CPU time from /proc/<pid>/stat and /api/v1/metrics before and after
// the measured window (loop overruns, p99 period jitter, frames dropped). The report is JSON.
// Boost.Beast is compiled in this one translation unit.
#include "tools/bench_ws/bench_ws.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "server/io/json_input.hpp"
#include "server/net/frame_codec.hpp"
#include "tools/bench_ws/bench_options.hpp"
#include "tools/bench_ws/frame_stamps.hpp"
#include "tools/bench_ws/stats.hpp"

namespace psplab {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// Series of /api/v1/metrics the report reads (docs/protocol.md, "metrics").
constexpr const char* kOverruns = "psplab_loop_overruns_total";
constexpr const char* kSteps = "psplab_loop_steps_total";
constexpr const char* kJitter = "psplab_loop_period_jitter_seconds";
constexpr const char* kFramesSent = "psplab_ws_frames_sent_total";
constexpr const char* kFramesDropped = "psplab_ws_frames_dropped_total";
constexpr const char* kBytesSent = "psplab_ws_bytes_sent_total";

/// One blocking request on its own connection (metrics around the window, the sessions); the body
/// of a 2xx answer, nothing otherwise.
std::optional<std::string> http_call(const BenchOptions& o, http::verb method, const std::string& target,
                                     const std::string& body = {}) {
  try {
    asio::io_context ioc;
    tcp::resolver resolver(ioc);
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(10));
    stream.connect(resolver.resolve(o.host, o.port));
    http::request<http::string_body> req{method, target, 11};
    req.set(http::field::host, o.host);
    if (method != http::verb::get) req.set(http::field::content_type, "application/json");
    if (!o.token.empty()) req.set(http::field::authorization, "Bearer " + o.token);
    req.body() = body;
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    beast::error_code ignored;
    stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
    if (res.result_int() / 100 != 2) return std::nullopt;
    return res.body();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> http_get(const BenchOptions& o, const std::string& target) {
  return http_call(o, http::verb::get, target);
}

/// Connects `stream` to the server: from the `index`-th address of --bind-from when it is given (a
/// socket bound first, then one connect), else from wherever the kernel picks. `done(ec)` follows.
template <class Handler>
void connect_client(beast::tcp_stream& stream, const BenchOptions& options, int index,
                    const tcp::resolver::results_type& endpoints, Handler done) {
  stream.expires_after(std::chrono::seconds(10));
  if (!options.bind_from) {
    stream.async_connect(endpoints, [done](beast::error_code ec, const tcp::endpoint&) { done(ec); });
    return;
  }
  const auto local = asio::ip::address_v4(options.bind_from->first + 1 + static_cast<std::uint32_t>(index));
  beast::error_code ec;
  stream.socket().open(tcp::v4(), ec);
  if (!ec) stream.socket().set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) stream.socket().bind(tcp::endpoint(local, 0), ec);
  if (ec) {
    asio::post(stream.get_executor(), [done, ec] { done(ec); });
    return;
  }
  stream.async_connect(endpoints.begin()->endpoint(), done);
}

// ---- the measured window -----------------------------------------------------------------

/// The window all clients count in, shared by the single-threaded clients.
struct Window {
  Clock::time_point start = Clock::time_point::max(), end = Clock::time_point::max();
  bool contains(Clock::time_point t) const { return t >= start && t < end; }
};

/// What one client saw inside the window.
struct ClientStats {
  std::uint64_t frames = 0;        ///< state frames (ws) or 200 responses (state)
  std::uint64_t bytes = 0;         ///< payload bytes of those frames / bodies
  std::uint64_t events = 0;        ///< other text messages (events, replies)
  std::uint64_t failures = 0;      ///< frames without a stamp, non-200 responses
  std::vector<double> latency_ms;  ///< newest sample's age at receipt (ws), request latency (state)
  std::vector<double> oldest_ms;   ///< oldest sample's age at receipt (ws)
};

/// One WebSocket subscriber.
class WsClient : public std::enable_shared_from_this<WsClient> {
 public:
  /// `session`: a student session's id ("" for the main session).
  WsClient(asio::io_context& ioc, const BenchOptions& options, const Window& window, std::string session, int index)
      : ws_(ioc), options_(options), window_(window), session_(std::move(session)), index_(index) {}

  void start(const tcp::resolver::results_type& endpoints) {
    connect_client(beast::get_lowest_layer(ws_), options_, index_, endpoints,
                   [self = shared_from_this()](beast::error_code ec) { self->on_connect(ec); });
  }

  void close() {
    closing_ = true;
    if (state_ != State::open) return;
    state_ = State::closing;
    ws_.async_close(websocket::close_code::normal,
                    [self = shared_from_this()](beast::error_code) { self->state_ = State::closed; });
  }

  bool ready() const { return hello_ || state_ == State::closed; }
  bool closed() const { return state_ == State::closed; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  const ClientStats& stats() const { return stats_; }

 private:
  enum class State { connecting, open, closing, closed };

  void fail(const std::string& what, beast::error_code ec) {
    if (!closing_ && error_.empty()) error_ = what + ": " + ec.message();
    state_ = State::closed;
  }

  void on_connect(beast::error_code ec) {
    if (ec) return fail("connect", ec);
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
    const std::string target = "/ws?rate=" + std::to_string(static_cast<int>(options_.rate)) +
                               "&format=" + options_.format + (session_.empty() ? "" : "&session=" + session_);
    ws_.async_handshake(options_.host + ":" + options_.port, target,
                        beast::bind_front_handler(&WsClient::on_handshake, shared_from_this()));
  }

  void on_handshake(beast::error_code ec) {
    if (ec) return fail("handshake", ec);
    state_ = State::open;
    do_read();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&WsClient::on_read, shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t bytes) {
    const Clock::time_point now = Clock::now();
    if (ec) return fail("read", ec);
    const std::string_view message(static_cast<const char*>(buffer_.cdata().data()), buffer_.size());
    if (!hello_) {
      hello_ = true;
      layout_ = layout_from_hello(json::parse(message, nullptr, false));
    } else if (window_.contains(now)) {
      count(message, bytes, now);
    }
    buffer_.consume(buffer_.size());
    if (state_ == State::open) do_read();
  }

  void count(std::string_view message, std::size_t bytes, Clock::time_point now) {
    const auto format = ws_.got_text() ? net::FrameFormat::json_text : net::FrameFormat::binary;
    const std::optional<net::DecodedStateFrame> frame = net::decode_state_frame(format, message, layout_.row_size);
    if (!frame && ws_.got_text() && !is_state_message(message)) {
      ++stats_.events;
      return;
    }
    const std::optional<FrameStamps> stamps = main_robot_stamps(frame, layout_);
    ++stats_.frames;
    stats_.bytes += bytes;
    if (!stamps) {
      ++stats_.failures;
      return;
    }
    const auto at = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
    stats_.latency_ms.push_back(static_cast<double>(at - stamps->newest) * 1e-6);
    stats_.oldest_ms.push_back(static_cast<double>(at - stamps->oldest) * 1e-6);
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  const BenchOptions& options_;
  const Window& window_;
  std::string session_;
  int index_;
  State state_ = State::connecting;
  bool closing_ = false;  ///< close() was called: errors from here on are the end of the run
  bool hello_ = false;
  RowLayout layout_;
  std::string error_;
  ClientStats stats_;
};

/// One keep-alive HTTP connection sending GET /api/v1/state back to back.
class StateClient : public std::enable_shared_from_this<StateClient> {
 public:
  StateClient(asio::io_context& ioc, const BenchOptions& options, const Window& window, const std::string&, int index)
      : stream_(ioc),
        options_(options),
        window_(window),
        index_(index),
        request_{http::verb::get, "/api/v1/state", 11} {
    request_.set(http::field::host, options.host + ":" + options.port);
    request_.keep_alive(true);
  }

  void start(const tcp::resolver::results_type& endpoints) {
    connect_client(stream_, options_, index_, endpoints,
                   [self = shared_from_this()](beast::error_code ec) { self->on_connect(ec); });
  }

  void close() {
    stopping_ = true;
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  }

  bool ready() const { return connected_ || done_; }
  bool closed() const { return done_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  const ClientStats& stats() const { return stats_; }

 private:
  void fail(const std::string& what, beast::error_code ec) {
    if (!stopping_ && error_.empty()) error_ = what + ": " + ec.message();
    done_ = true;
  }

  void on_connect(beast::error_code ec) {
    if (ec) return fail("connect", ec);
    connected_ = true;
    send();
  }

  void send() {
    if (stopping_) {
      done_ = true;
      return;
    }
    stream_.expires_after(std::chrono::seconds(10));
    sent_ = Clock::now();
    http::async_write(stream_, request_, beast::bind_front_handler(&StateClient::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    if (ec) return fail("write", ec);
    response_ = {};
    http::async_read(stream_, buffer_, response_, beast::bind_front_handler(&StateClient::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    const Clock::time_point now = Clock::now();
    if (ec) return fail("read", ec);
    if (window_.contains(sent_)) {
      if (response_.result() == http::status::ok) {
        ++stats_.frames;
        stats_.bytes += response_.body().size();
        stats_.latency_ms.push_back(std::chrono::duration<double, std::milli>(now - sent_).count());
      } else {
        ++stats_.failures;
      }
    }
    if (!response_.keep_alive()) {
      error_ = "server closed the keep-alive connection";
      done_ = true;
      return;
    }
    send();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  const BenchOptions& options_;
  const Window& window_;
  int index_;
  http::request<http::empty_body> request_;
  http::response<http::string_body> response_;
  Clock::time_point sent_;
  bool connected_ = false, done_ = false, stopping_ = false;
  std::string error_;
  ClientStats stats_;
};

/// CPU time this process used so far [s].
double own_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

/// The server's resident set [bytes]; 0 without --server-pid or when it cannot be read.
double server_rss(const BenchOptions& options) {
  return options.server_pid ? read_process_rss(options.server_pid).value_or(0) : 0;
}

/// Runs the clients through connect → warm-up → window → close and builds the report.
/// Creates `--sessions` student sessions; their ids, "" first for the main session.
std::vector<std::string> create_sessions(const BenchOptions& options) {
  std::vector<std::string> ids{""};
  for (int k = 0; k < options.sessions; ++k) {
    const auto made = http_call(options, http::verb::post, "/api/v1/sessions",
                                json{{"name", "bench-ws " + std::to_string(k)}}.dump());
    if (!made)
      throw InputError("--sessions", "the server refused session " + std::to_string(k + 1) +
                                         " (its --max-sessions, or the teacher's --token?)");
    ids.push_back(json::parse(*made).at("id").get<std::string>());
  }
  return ids;
}

/// GET /metrics of every session, main first.
std::vector<MetricSamples> session_metrics(const BenchOptions& options, const std::vector<std::string>& ids) {
  std::vector<MetricSamples> out;
  for (const std::string& id : ids)
    out.push_back(parse_prometheus(
        http_get(options, id.empty() ? "/api/v1/metrics" : "/api/v1/sessions/" + id + "/metrics").value_or("")));
  return out;
}

/// {"count", "overruns_total", "overruns_worst", "realtime_factor_min", "realtime_factor_mean"} of the
/// student sessions' loops over the window (the main session is the report's "loop").
json sessions_report(const std::vector<MetricSamples>& before, const std::vector<MetricSamples>& after,
                     double control_period, double measured) {
  double total = 0, worst = 0, rtf_min = 1e300, rtf_sum = 0;
  for (std::size_t k = 1; k < before.size(); ++k) {
    const double overruns = counter_delta(before[k], after[k], kOverruns).value_or(0);
    const double rtf = counter_delta(before[k], after[k], kSteps).value_or(0) * control_period / measured;
    total += overruns;
    worst = std::max(worst, overruns);
    rtf_min = std::min(rtf_min, rtf);
    rtf_sum += rtf;
  }
  const double n = static_cast<double>(before.size() - 1);
  return {{"count", before.size() - 1},
          {"overruns_total", total},
          {"overruns_worst", worst},
          {"realtime_factor_min", n > 0 ? json(rtf_min) : json(nullptr)},
          {"realtime_factor_mean", n > 0 ? json(rtf_sum / n) : json(nullptr)}};
}

template <class Client>
json run_clients(const BenchOptions& options, std::ostream& err) {
  asio::io_context ioc;
  Window window;
  const auto endpoints = tcp::resolver(ioc).resolve(options.host, options.port);
  const double rss_before = server_rss(options);
  const std::vector<std::string> sessions = create_sessions(options);
  const double rss_made = server_rss(options);
  std::vector<std::shared_ptr<Client>> clients;
  for (int i = 0; i < options.clients; ++i) {
    clients.push_back(std::make_shared<Client>(ioc, options, window, sessions[i % sessions.size()], i));
    clients.back()->start(endpoints);
  }
  const auto run_until = [&](const std::function<bool()>& done, Clock::time_point deadline) {
    while (!done() && Clock::now() < deadline) {
      ioc.run_for(std::min<Clock::duration>(deadline - Clock::now(), std::chrono::milliseconds(20)));
      if (ioc.stopped()) {  // out of work (every client gone): let the clock run without spinning
        ioc.restart();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  };
  const auto all = [&](bool (Client::*test)() const) {
    return [&clients, test] {
      for (const auto& c : clients)
        if (!((*c).*test)()) return false;
      return true;
    };
  };
  run_until(all(&Client::ready), Clock::now() + std::chrono::seconds(15));
  run_until([] { return false; },
            Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.warmup)));

  const std::vector<MetricSamples> sessions_before = session_metrics(options, sessions);
  const MetricSamples& before = sessions_before.front();
  const auto cpu_before = options.server_pid ? read_process_cpu(options.server_pid) : std::nullopt;
  const double own_before = own_cpu_seconds();
  window.start = Clock::now();
  window.end =
      window.start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.duration));
  run_until([] { return false; }, window.end);
  const double measured = std::chrono::duration<double>(Clock::now() - window.start).count();
  const auto cpu_after = options.server_pid ? read_process_cpu(options.server_pid) : std::nullopt;
  const double rss_full = server_rss(options);
  const double own_used = own_cpu_seconds() - own_before;
  const std::vector<MetricSamples> sessions_after = session_metrics(options, sessions);
  const MetricSamples& after = sessions_after.front();
  for (const auto& c : clients) c->close();
  run_until(all(&Client::closed), Clock::now() + std::chrono::seconds(3));
  for (std::size_t k = 1; k < sessions.size(); ++k)
    http_call(options, http::verb::delete_, "/api/v1/sessions/" + sessions[k]);

  std::vector<std::uint64_t> frames;
  std::vector<double> latency, oldest;
  std::uint64_t bytes = 0, events = 0, failures = 0;
  std::size_t connect_errors = 0;
  for (const auto& c : clients) {
    const ClientStats& s = c->stats();
    frames.push_back(s.frames);
    latency.insert(latency.end(), s.latency_ms.begin(), s.latency_ms.end());
    oldest.insert(oldest.end(), s.oldest_ms.begin(), s.oldest_ms.end());
    bytes += s.bytes;
    events += s.events;
    failures += s.failures;
    if (c->failed()) {
      if (connect_errors == 0) err << "bench-ws: a client failed: " << c->error() << "\n";
      ++connect_errors;
    }
  }

  if (connect_errors == clients.size())
    throw InputError("--port", "no client could connect to " + options.host + ":" + options.port);

  json report = {{"mode", options.mode},
                 {"host", options.host},
                 {"port", options.port},
                 {"clients", options.clients},
                 {"duration_s", measured},
                 {"clients_failed", connect_errors},
                 {"bytes_per_s", static_cast<double>(bytes) / measured}};
  const auto delta = [&](const char* series) -> json {
    const auto d = counter_delta(before, after, series);
    return d ? json(*d) : json(nullptr);
  };
  if (options.mode == "ws") {
    const double expected = options.rate * options.duration;
    const Delivery d = delivery(frames, expected);
    report["rate_hz"] = options.rate;
    report["format"] = options.format;
    report["frames"] = {{"expected_per_client", expected},
                        {"min_ratio", d.min_ratio},
                        {"mean_ratio", d.mean_ratio},
                        {"total", d.total_frames},
                        {"clients_below_99_percent", d.clients_below_99},
                        {"without_stamp", failures},
                        {"other_messages", events}};
    report["latency_ms"] = to_json(summarize(latency));
    report["oldest_sample_age_ms"] = to_json(summarize(oldest));
    report["server_ws"] = {
        {"frames_sent", delta(kFramesSent)},
        {"frames_dropped", delta(kFramesDropped)},
        {"bytes_sent_per_s",
         after.count(kBytesSent) ? json(*counter_delta(before, after, kBytesSent) / measured) : json(nullptr)}};
  } else {
    const Distribution d = summarize(latency);
    report["requests_per_s"] = static_cast<double>(d.count) / measured;
    report["non_200"] = failures;
    report["latency_ms"] = to_json(d);
  }
  const auto jitter = histogram_quantile_delta(before, after, kJitter, 0.99);
  report["loop"] = {{"steps", delta(kSteps)},
                    {"overruns", delta(kOverruns)},
                    {"jitter_p99_us", jitter ? json(*jitter * 1e6) : json(nullptr)},
                    {"metrics_read", !after.empty()}};
  // since the server started, at 1 µs resolution (the server's fine histogram)
  const auto gauge_us = [&](const char* name) {
    const auto it = after.find(name);
    return it == after.end() ? json(nullptr) : json(it->second * 1e6);
  };
  report["loop"]["jitter_since_start_us"] = {{"p50", gauge_us("psplab_loop_period_jitter_p50_seconds")},
                                             {"p99", gauge_us("psplab_loop_period_jitter_p99_seconds")},
                                             {"p999", gauge_us("psplab_loop_period_jitter_p999_seconds")},
                                             {"max", gauge_us("psplab_loop_period_jitter_max_seconds")}};
  const auto percent_of_window = [&](const char* name) {
    const auto d = counter_delta(before, after, name);
    return d ? json(100.0 * *d / measured) : json(nullptr);
  };
  report["loop"]["thread_cpu_percent"] = percent_of_window("psplab_loop_cpu_seconds_total");
  report["loop"]["spin_cpu_percent"] = percent_of_window("psplab_loop_spin_seconds_total");
  const double server_cpu = cpu_before && cpu_after ? cpu_after->total() - cpu_before->total() : -1;  // [s]
  if (server_cpu >= 0) report["server_cpu_percent"] = 100.0 * server_cpu / measured;
  if (rss_full > 0) report["server_rss_mib"] = rss_full / (1 << 20);
  report["bench_cpu_percent"] = 100.0 * own_used / measured;
  if (options.sessions > 0) {
    const auto config = http_get(options, "/api/v1/config");
    const double period = config ? json::parse(*config)["simulation"].value("control_period", 1e-3) : 1e-3;
    report["sessions"] = sessions_report(sessions_before, sessions_after, period, measured);
    // per student session: the RSS its creation added (idle) and at the end of the window (its
    // rings and history full), and a share of the server's CPU (main session included)
    const double n = options.sessions;
    if (rss_before > 0 && rss_made > 0)
      report["sessions"]["rss_made_mib_each"] = (rss_made - rss_before) / n / (1 << 20);
    if (rss_before > 0 && rss_full > 0)
      report["sessions"]["rss_full_mib_each"] = (rss_full - rss_before) / n / (1 << 20);
    if (server_cpu >= 0) report["sessions"]["server_cpu_percent_each"] = 100.0 * server_cpu / measured / (n + 1);
  }
  return report;
}

}  // namespace

int cmd_bench_ws(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const BenchOptions options = parse_bench_options(args);
  json report;
  try {
    report = options.mode == "ws" ? run_clients<WsClient>(options, err) : run_clients<StateClient>(options, err);
  } catch (const boost::system::system_error& e) {
    throw InputError("--host", "cannot reach " + options.host + ":" + options.port + " (" + e.code().message() + ")");
  }
  out << report.dump(2) << "\n";
  return 0;
}

}  // namespace psplab
