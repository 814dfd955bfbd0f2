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

namespace {

void write_histogram(PrometheusText& out, std::string_view name, std::string_view help,
                     const live::TimingHistogram& h) {
  std::array<double, live::kTimingBucketsNs.size()> upper{};
  for (std::size_t i = 0; i < upper.size(); ++i) upper[i] = static_cast<double>(live::kTimingBucketsNs[i]) * 1e-9;
  out.histogram(name, help, upper, h.counts, h.sum_s);
}

/// The history recorder's figures: every session's, whichever session's /metrics asks.
void write_history_metrics(const live::HistoryRecorder& recorder, PrometheusText& out) {
  std::vector<std::pair<std::string, double>> bytes, missed;
  for (const live::HistoryFigures& f : recorder.figures()) {
    bytes.emplace_back(f.name, static_cast<double>(f.bytes));
    missed.emplace_back(f.name, static_cast<double>(f.missed));
  }
  out.labelled("psplab_history_bytes", "gauge",
               "Bytes of history rows a session holds (its robots' tiers; at most psplab_history_budget_bytes).",
               "session", bytes);
  out.scalar("psplab_history_budget_bytes", "gauge", "Most bytes of history rows one session may hold.",
             static_cast<double>(live::kHistoryBudgetBytes));
  out.labelled("psplab_history_missed_samples_total", "counter",
               "Samples a session's rings overwrote before the history recorder read them (gaps in its history).",
               "session", missed);
  out.scalar("psplab_history_polls_total", "counter", "Passes of the history recorder over every session.",
             static_cast<double>(recorder.polls()));
}

}  // namespace

std::string session_metrics_text(const live::LiveSession& session, const live::HistoryRecorder& recorder,
                                 const NetMetrics& metrics, const classroom::CodeFigures& codes,
                                 const store::StoreWriter* store) {
  PrometheusText out;
  const live::LoopMetrics m = session.metrics();
  write_histogram(out, "psplab_loop_period_jitter_seconds", "Wake-up minus deadline of real-time steps.", m.jitter);
  write_histogram(out, "psplab_loop_step_compute_seconds",
                  "Wall time of one loop iteration (commands, every robot's step).", m.compute);
  out.scalar("psplab_loop_period_jitter_p50_seconds", "gauge",
             "Median period jitter since the start (1 us resolution).", m.jitter_quantiles.p50_s);
  out.scalar("psplab_loop_period_jitter_p99_seconds", "gauge",
             "99th percentile of the period jitter since the start (1 us resolution).", m.jitter_quantiles.p99_s);
  out.scalar("psplab_loop_period_jitter_p999_seconds", "gauge",
             "99.9th percentile of the period jitter since the start (1 us resolution).", m.jitter_quantiles.p999_s);
  out.scalar("psplab_loop_period_jitter_max_seconds", "gauge", "Largest period jitter since the start.",
             m.jitter.max_s);
  out.scalar("psplab_loop_spin_seconds_total", "counter",
             "Time the simulation thread polled the clock before deadlines (the spin window's CPU cost).", m.spin_s);
  out.scalar("psplab_loop_cpu_seconds_total", "counter", "CPU time of the simulation thread.", m.cpu_s);
  out.scalar("psplab_loop_steps_total", "counter", "Loop iterations that stepped the robots.",
             static_cast<double>(m.steps));
  out.scalar("psplab_loop_overruns_total", "counter", "Real-time steps that finished after the next deadline.",
             static_cast<double>(m.overruns));
  out.scalar("psplab_loop_commands_total", "counter", "Commands the simulation thread applied or answered.",
             static_cast<double>(m.commands));
  out.scalar("psplab_loop_commands_busy_total", "counter", "Commands refused because the queue was full.",
             static_cast<double>(m.refused_busy));
  out.scalar("psplab_loop_events_lost_total", "counter", "Events the simulation thread could not queue.",
             static_cast<double>(m.events_lost));
  out.scalar("psplab_loop_realtime_priority", "gauge", "1 when SCHED_FIFO was granted to the simulation thread.",
             m.realtime_priority ? 1 : 0);
  const live::SessionState s = session.state();
  out.scalar("psplab_sim_step", "gauge", "Steps since the start or the last reset.", static_cast<double>(s.step));
  out.scalar("psplab_sim_paused", "gauge", "1 while paused.", s.paused ? 1 : 0);
  out.scalar("psplab_sim_speed", "gauge", "Real-time factor (+Inf: as fast as possible).", s.speed);
  out.scalar("psplab_sim_robots", "gauge", "Robots stepped: the main one and the ghosts.",
             static_cast<double>(s.robots.size()));
  write_history_metrics(recorder, out);
  write_net_metrics(metrics, out);
  out.scalar("psplab_class_code_wrong_total", "counter", "Wrong class codes typed to join the class.",
             static_cast<double>(codes.wrong));
  out.scalar("psplab_class_code_backoff_total", "counter",
             "Attempts to join refused (429) while their address was backing off after wrong class codes.",
             static_cast<double>(codes.backed_off));
  if (store) {
    out.scalar("psplab_store_write_failures_total", "counter",
               "Writes to the store that failed (a full disk, a store gone read-only).",
               static_cast<double>(store->failures()));
    out.scalar("psplab_store_failing", "gauge", "1 while the store's last write failed.", store->failing() ? 1 : 0);
  }
  return out.text();
}

}  // namespace psplab::net
