#include "server/net/metrics.hpp"

#include <charconv>
#include <cmath>
#include <vector>

namespace psplab::net {

void NetMetrics::count_response(int status) {
  const std::size_t i =
      status >= 0 && status < static_cast<int>(requests_by_status.size()) ? static_cast<std::size_t>(status) : 500;
  requests_by_status[i].fetch_add(1, std::memory_order_relaxed);
}

std::string prometheus_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

void PrometheusText::header(std::string_view name, std::string_view type, std::string_view help) {
  text_.append("# HELP ").append(name).append(" ").append(help).append("\n");
  text_.append("# TYPE ").append(name).append(" ").append(type).append("\n");
}

void PrometheusText::scalar(std::string_view name, std::string_view type, std::string_view help, double value) {
  header(name, type, help);
  text_.append(name).append(" ").append(prometheus_number(value)).append("\n");
}

void PrometheusText::labelled(std::string_view name, std::string_view type, std::string_view help,
                              std::string_view label, std::span<const std::pair<std::string, double>> samples) {
  header(name, type, help);
  for (const auto& [value, v] : samples)
    text_.append(name)
        .append("{")
        .append(label)
        .append("=\"")
        .append(value)
        .append("\"} ")
        .append(prometheus_number(v))
        .append("\n");
}

void PrometheusText::histogram(std::string_view name, std::string_view help, std::span<const double> upper,
                               std::span<const std::uint64_t> counts, double sum) {
  header(name, "histogram", help);
  std::uint64_t cumulative = 0;
  const std::string base(name);
  for (std::size_t i = 0; i <= upper.size() && i < counts.size(); ++i) {
    cumulative += counts[i];
    const std::string le = i < upper.size() ? prometheus_number(upper[i]) : "+Inf";
    text_.append(base)
        .append("_bucket{le=\"")
        .append(le)
        .append("\"} ")
        .append(std::to_string(cumulative))
        .append("\n");
  }
  text_.append(base).append("_sum ").append(prometheus_number(sum)).append("\n");
  text_.append(base).append("_count ").append(std::to_string(cumulative)).append("\n");
}

void write_net_metrics(const NetMetrics& m, PrometheusText& out) {
  const auto get = [](const auto& a) { return static_cast<double>(a.load(std::memory_order_relaxed)); };
  out.scalar("psplab_http_connections", "gauge", "Open HTTP connections.", get(m.http_connections));
  out.scalar("psplab_ws_clients", "gauge", "Open WebSocket sessions.", get(m.ws_clients));
  out.scalar("psplab_ws_connects_total", "counter", "WebSocket sessions accepted since start.", get(m.ws_connects));
  out.scalar("psplab_ws_frames_sent_total", "counter", "State frames written to clients.", get(m.frames_sent));
  out.scalar("psplab_ws_frames_dropped_total", "counter",
             "State frames dropped from full client queues (slow clients).", get(m.frames_dropped));
  out.scalar("psplab_ws_frames_serialised_total", "counter", "State frames built (once per rate/decimation group).",
             get(m.frames_serialised));
  out.scalar("psplab_ws_events_sent_total", "counter", "Event messages written to clients.", get(m.events_sent));
  out.scalar("psplab_ws_bytes_sent_total", "counter", "WebSocket payload bytes written.", get(m.bytes_sent));
  out.scalar("psplab_clients_refused_total", "counter", "Connections refused at the client limit.",
             get(m.clients_refused));
  out.scalar("psplab_clients_refused_per_address_total", "counter",
             "Connections refused at the per-address client limit.", get(m.clients_refused_per_address));
  out.scalar("psplab_connections_evicted_total", "counter",
             "Idle connections closed to admit a new one at a client limit.", get(m.connections_evicted));
  out.scalar("psplab_http_header_timeouts_total", "counter",
             "HTTP connections closed because a request header did not arrive in time.", get(m.header_timeouts));
  out.scalar("psplab_ws_slow_clients_closed_total", "counter", "Sockets closed because their event backlog overflowed.",
             get(m.slow_clients_closed));
  std::vector<std::pair<std::string, double>> by_status;
  for (std::size_t s = 0; s < m.requests_by_status.size(); ++s)
    if (const double n = get(m.requests_by_status[s]); n > 0) by_status.emplace_back(std::to_string(s), n);
  out.labelled("psplab_http_requests_total", "counter", "HTTP responses by status code.", "status", by_status);
}

}  // namespace psplab::net
