#pragma once
// Counters of the network side and the Prometheus text format (version 0.0.4) they are shown
// in at GET /api/v1/metrics, together with the loop's own timing figures.
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "server/classroom/code_guard.hpp"
#include "server/live/history_recorder.hpp"
#include "server/live/live_session.hpp"
#include "server/store/store_writer.hpp"

namespace psplab::net {

/// Network counters, updated lock-free from any thread.
struct NetMetrics {
  std::atomic<std::int64_t> http_connections{0};              ///< open HTTP connections (gauge)
  std::atomic<std::int64_t> ws_clients{0};                    ///< open WebSocket sessions (gauge)
  std::atomic<std::uint64_t> ws_connects{0};                  ///< WebSocket sessions accepted since start
  std::atomic<std::uint64_t> frames_sent{0};                  ///< state frames written to a socket
  std::atomic<std::uint64_t> frames_dropped{0};               ///< state frames dropped from a full client queue
  std::atomic<std::uint64_t> events_sent{0};                  ///< event messages written
  std::atomic<std::uint64_t> bytes_sent{0};                   ///< WebSocket payload bytes written
  std::atomic<std::uint64_t> frames_serialised{0};            ///< state frames built (once per group, not per client)
  std::atomic<std::uint64_t> clients_refused{0};              ///< connections refused at the client limit
  std::atomic<std::uint64_t> clients_refused_per_address{0};  ///< refused at the per-address client limit
  std::atomic<std::uint64_t> connections_evicted{0};          ///< idle connections closed to admit a new one at a limit
  std::atomic<std::uint64_t> header_timeouts{0};              ///< HTTP connections closed: request header too slow
  std::atomic<std::uint64_t> slow_clients_closed{0};          ///< sockets closed because their event backlog overflowed
  std::array<std::atomic<std::uint64_t>, 600> requests_by_status{};  ///< HTTP responses by status code

  /// Counts one response (status outside [0, 600) is counted as 500).
  void count_response(int status);
};

/// Builds Prometheus text: each metric with its # HELP and # TYPE lines.
class PrometheusText {
 public:
  /// A counter or gauge without labels.
  void scalar(std::string_view name, std::string_view type, std::string_view help, double value);
  /// A counter or gauge with one sample per label value: name{label="value"} v.
  void labelled(std::string_view name, std::string_view type, std::string_view help, std::string_view label,
                std::span<const std::pair<std::string, double>> samples);
  /// A histogram from per-bucket (non-cumulative) counts: `upper[i]` bounds bucket i, the last
  /// count (counts.size() == upper.size() + 1) is the overflow; `sum` the sum of observations.
  void histogram(std::string_view name, std::string_view help, std::span<const double> upper,
                 std::span<const std::uint64_t> counts, double sum);
  const std::string& text() const { return text_; }

 private:
  void header(std::string_view name, std::string_view type, std::string_view help);
  std::string text_;
};

/// Adds the network counters of `m` to `out`.
void write_net_metrics(const NetMetrics& m, PrometheusText& out);

/// GET /metrics of one session: its loop's timing and state, every session's history figures and the
/// network counters, as Prometheus text.
std::string session_metrics_text(const live::LiveSession& session, const live::HistoryRecorder& recorder,
                                 const NetMetrics& metrics, const classroom::CodeFigures& codes,
                                 const store::StoreWriter* store);
/// A number as Prometheus writes it (shortest round-trip form, +Inf/-Inf/NaN spelled out).
std::string prometheus_number(double v);

}  // namespace psplab::net
