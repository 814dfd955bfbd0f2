#include "tools/bench_ws/stats.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include <unistd.h>

namespace psplab {

std::optional<double> percentile(std::vector<double> samples, double q) {
  if (samples.empty()) return std::nullopt;
  const auto n = samples.size();
  // rank = ceil(q·n), 1-based; q = 0 → the minimum.
  const auto rank = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(q * static_cast<double>(n))), 1, n);
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(rank - 1), samples.end());
  return samples[rank - 1];
}

Distribution summarize(const std::vector<double>& samples) {
  Distribution d;
  d.count = samples.size();
  if (samples.empty()) return d;
  d.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
  d.p50 = *percentile(samples, 0.50);
  d.p99 = *percentile(samples, 0.99);
  d.max = *std::max_element(samples.begin(), samples.end());
  return d;
}

nlohmann::json to_json(const Distribution& d) {
  return {{"count", d.count}, {"mean", d.mean}, {"p50", d.p50}, {"p99", d.p99}, {"max", d.max}};
}

std::optional<ProcessCpu> parse_proc_stat(std::string_view text, double ticks_per_second) {
  // "pid (comm) state ppid …": fields after the last ')' start at field 3 (state).
  const auto close = text.rfind(')');
  if (close == std::string_view::npos) return std::nullopt;
  std::istringstream rest{std::string(text.substr(close + 1))};
  std::string field;
  double utime = 0, stime = 0;
  for (int index = 3; index <= 15 && rest >> field; ++index) {
    if (index == 14 && !(std::istringstream(field) >> utime)) return std::nullopt;
    if (index == 15) {
      if (!(std::istringstream(field) >> stime)) return std::nullopt;
      return ProcessCpu{utime / ticks_per_second, stime / ticks_per_second};
    }
  }
  return std::nullopt;
}

std::optional<ProcessCpu> read_process_cpu(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return parse_proc_stat(text.str(), static_cast<double>(sysconf(_SC_CLK_TCK)));
}

std::optional<double> parse_proc_status_rss(std::string_view text) {
  const auto at = text.find("VmRSS:");
  if (at == std::string_view::npos) return std::nullopt;
  std::istringstream line{std::string(text.substr(at + 6, 40))};
  double kib = 0;
  std::string unit;
  if (!(line >> kib >> unit) || unit != "kB") return std::nullopt;
  return kib * 1024;
}

std::optional<double> read_process_rss(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return parse_proc_status_rss(text.str());
}

MetricSamples parse_prometheus(std::string_view text) {
  MetricSamples out;
  std::istringstream lines{std::string(text)};
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    // The series ends at the space after the closing '}' (label values may hold spaces).
    const auto brace = line.find('{');
    const auto series_end = line.find(' ', brace == std::string::npos ? 0 : line.find('}', brace));
    if (series_end == std::string::npos) continue;
    std::istringstream value_text(line.substr(series_end + 1));
    std::string value_word;
    value_text >> value_word;
    double value = 0;
    if (value_word == "+Inf")
      value = std::numeric_limits<double>::infinity();
    else if (value_word == "-Inf")
      value = -std::numeric_limits<double>::infinity();
    else if (value_word == "NaN")
      value = std::numeric_limits<double>::quiet_NaN();
    else if (!(std::istringstream(value_word) >> value))
      continue;
    out[line.substr(0, series_end)] = value;
  }
  return out;
}

std::optional<double> counter_delta(const MetricSamples& before, const MetricSamples& after,
                                    const std::string& series) {
  const auto a = after.find(series);
  if (a == after.end()) return std::nullopt;
  const auto b = before.find(series);
  return a->second - (b == before.end() ? 0.0 : b->second);
}

namespace {

/// The cumulative buckets (upper edge, count) of histogram `name` in one scrape, sorted by edge.
std::vector<std::pair<double, double>> buckets(const MetricSamples& samples, const std::string& name) {
  std::vector<std::pair<double, double>> out;
  const std::string prefix = name + "_bucket{";
  for (auto it = samples.lower_bound(prefix); it != samples.end() && it->first.rfind(prefix, 0) == 0; ++it) {
    const auto le = it->first.find("le=\"");
    if (le == std::string::npos) continue;
    const auto begin = le + 4, end = it->first.find('"', begin);
    const std::string edge = it->first.substr(begin, end - begin);
    double upper = std::numeric_limits<double>::infinity();
    if (edge != "+Inf" && !(std::istringstream(edge) >> upper)) continue;
    out.emplace_back(upper, it->second);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::optional<double> histogram_quantile_delta(const MetricSamples& before, const MetricSamples& after,
                                               const std::string& name, double q) {
  const auto a = buckets(after, name);
  if (a.empty()) return std::nullopt;
  const auto b = buckets(before, name);
  std::vector<std::pair<double, double>> gained;
  for (const auto& [edge, count] : a) {
    const auto match = std::find_if(b.begin(), b.end(), [edge = edge](const auto& e) { return e.first == edge; });
    gained.emplace_back(edge, count - (match == b.end() ? 0.0 : match->second));
  }
  const double total = gained.back().second;
  if (!(total > 0)) return std::nullopt;
  const double rank = q * total;
  double lower_edge = 0, lower_count = 0;
  for (const auto& [edge, count] : gained) {
    if (count >= rank) {
      if (std::isinf(edge)) return edge;
      const double in_bucket = count - lower_count;
      return in_bucket > 0 ? lower_edge + (edge - lower_edge) * (rank - lower_count) / in_bucket : edge;
    }
    lower_edge = edge;
    lower_count = count;
  }
  return gained.back().first;
}

Delivery delivery(const std::vector<std::uint64_t>& frames_per_client, double expected_per_client) {
  Delivery d;
  if (frames_per_client.empty() || !(expected_per_client > 0)) return d;
  d.min_ratio = std::numeric_limits<double>::infinity();
  double sum = 0;
  for (const std::uint64_t frames : frames_per_client) {
    const double ratio = static_cast<double>(frames) / expected_per_client;
    d.min_ratio = std::min(d.min_ratio, ratio);
    sum += ratio;
    d.total_frames += frames;
    if (ratio < 0.99) ++d.clients_below_99;
  }
  d.mean_ratio = sum / static_cast<double>(frames_per_client.size());
  return d;
}

}  // namespace psplab
