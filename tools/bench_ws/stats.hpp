#pragma once
// Statistics for the load tool (`psplab bench-ws`): percentiles of latencies, per-client
// delivery ratios, server CPU from /proc/<pid>/stat, and counters and histogram quantiles from the
// server's Prometheus text (/api/v1/metrics) taken before and after a run. No I/O but the
// /proc reader; everything else is pure so that tests can check it on inline fixtures.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace psplab {

/// Nearest-rank percentile: the smallest sample x such that at least q·n samples are ≤ x.
/// `q` in [0, 1]; q = 0 gives the minimum. Returns nullopt for no samples.
std::optional<double> percentile(std::vector<double> samples, double q);

/// Summary of one distribution (same unit as the samples).
struct Distribution {
  std::size_t count = 0;
  double mean = 0, p50 = 0, p99 = 0, max = 0;  ///< zero when count == 0
};
Distribution summarize(const std::vector<double>& samples);
nlohmann::json to_json(const Distribution& d);

/// CPU time a process has used so far (user + system) [s], from /proc/<pid>/stat.
struct ProcessCpu {
  double user = 0;    ///< [s]
  double system = 0;  ///< [s]
  double total() const { return user + system; }
};
/// Parses the text of /proc/<pid>/stat (fields 14 utime and 15 stime, in clock ticks of
/// `ticks_per_second`); the command name in parentheses may hold spaces and parentheses.
std::optional<ProcessCpu> parse_proc_stat(std::string_view text, double ticks_per_second);
/// Reads /proc/<pid>/stat; nullopt when the process does not exist.
std::optional<ProcessCpu> read_process_cpu(int pid);

/// The resident set [bytes] in the text of /proc/<pid>/status (its "VmRSS: N kB" line).
std::optional<double> parse_proc_status_rss(std::string_view text);
/// Reads /proc/<pid>/status; nullopt when the process does not exist.
std::optional<double> read_process_rss(int pid);

/// A Prometheus text exposition: each sample line "name{labels} value" keyed by its full series
/// text ("psplab_overruns_total", "psplab_period_seconds_bucket{le=\"0.0001\"}"). Comments and
/// lines that do not parse are skipped.
using MetricSamples = std::map<std::string, double>;
MetricSamples parse_prometheus(std::string_view text);

/// after − before of one series (0 when absent from both; nullopt when absent from `after`).
std::optional<double> counter_delta(const MetricSamples& before, const MetricSamples& after, const std::string& series);

/// The q-quantile of the observations a histogram `name` gained between two scrapes, from its
/// cumulative `name_bucket{le="…"}` series, interpolated linearly inside the bucket as
/// Prometheus' histogram_quantile() does (the lower edge of the first bucket taken as 0).
/// nullopt when the histogram is absent or gained no observations; +inf when the quantile lies
/// in the +Inf bucket.
std::optional<double> histogram_quantile_delta(const MetricSamples& before, const MetricSamples& after,
                                               const std::string& name, double q);

/// Frames one client received against the frames it should have got (rate × duration).
struct Delivery {
  double min_ratio = 0, mean_ratio = 0;  ///< received / expected, over the clients
  std::uint64_t total_frames = 0;
  std::size_t clients_below_99 = 0;  ///< clients that got < 99 % of their frames
};
Delivery delivery(const std::vector<std::uint64_t>& frames_per_client, double expected_per_client);

}  // namespace psplab
