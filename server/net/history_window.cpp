#include "server/net/history_window.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "server/io/json_input.hpp"
#include "server/io/samples_csv.hpp"
#include "server/live/history_row.hpp"
#include "server/live/live_json.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

json part_json(const HistoryPart& p, const std::vector<std::string>& fields) {
  json samples = json::array();
  for (const StampedSample& s : p.samples) samples.push_back(live::sample_json(s, fields));
  return {{"decimation", p.decimation},
          {"from_step", p.samples.front().sample.step},
          {"to_step", p.samples.back().sample.step},
          {"samples", std::move(samples)}};
}

}  // namespace

namespace {

constexpr std::size_t kHistoryDefaultLimit = 10000;  // samples per GET /history unless ?limit=

/// 400 naming query.limit when `samples` of `fields` numbers each are more than kMaxHistoryValues.
void require_values_within(std::size_t samples, std::size_t fields) {
  if (samples * fields <= kMaxHistoryValues) return;
  throw ApiError(400, "invalid_field",
                 std::to_string(samples) + " samples of " + std::to_string(fields) + " numbers are more than " +
                     std::to_string(kMaxHistoryValues) +
                     " numbers per reply: ask for fewer fields (?fields=), a larger decimation or a lower limit",
                 "query.limit");
}

/// An integer query parameter in [lo, hi], or `fallback` when absent.
std::int64_t query_integer(const std::map<std::string, std::string>& query, const std::string& name, std::int64_t lo,
                           std::int64_t hi, std::int64_t fallback) {
  const auto it = query.find(name);
  return it == query.end() ? fallback : parse_integer_argument(it->second, "query." + name, lo, hi);
}

/// ?fields=a,b as names of the sample field table (`kept`: of these only, else of the whole table).
std::vector<std::string> query_fields(const std::string& list_text, std::span<const std::string_view> kept) {
  std::vector<std::string> fields;
  std::string_view list = list_text;
  while (!list.empty()) {
    const std::string_view name = list.substr(0, list.find(','));
    list.remove_prefix(std::min(list.size(), name.size() + 1));
    if (sample_field_index(name) == kSampleFieldCount)
      throw ApiError(400, "invalid_field",
                     "unknown field \"" + std::string(name) + "\" (one of: " + sample_fields_csv_header() + ")",
                     "query.fields");
    if (!kept.empty() && std::find(kept.begin(), kept.end(), name) == kept.end()) {
      std::string names;
      for (std::string_view k : kept) {
        if (!names.empty()) names += ',';
        names += k;
      }
      throw ApiError(400, "invalid_field",
                     "the history does not keep \"" + std::string(name) + "\" (a window has: " + names + ")",
                     "query.fields");
    }
    fields.emplace_back(name);
  }
  return fields;
}

}  // namespace

HistoryParts history_parts(const live::LiveSession& session, const live::SessionHistory& history,
                           const HistoryWindowRequest& request) {
  const live::HistoryLayout& layout = history.layout();
  const auto window_steps = static_cast<std::int64_t>(std::llround(request.window / layout.control_period));
  std::int64_t latest = -1;  // the robot's newest step now (-1: none in this run yet)
  for (const live::RobotStatus& r : session.state().robots)
    if (r.robot == request.robot && r.latest) latest = r.latest->sample.step;

  const std::int64_t start = (request.until ? std::min(latest, *request.until) : latest) - window_steps;
  live::HistoryCopy recorded = history.copy(request.robot, start);
  std::vector<StampedSample> ring;  // the steps after the recorded ones
  live::RingRead read =
      session.copy_since(request.robot, recorded.found ? recorded.next_step : std::max<std::int64_t>(0, start), ring);
  if (recorded.found && read.run != recorded.run) {  // a new run since the last poll: the ring has all of it
    recorded = {};
    ring.clear();
    read = session.copy_since(request.robot, 0, ring);
  }
  std::int64_t last = !ring.empty() ? ring.back().sample.step : recorded.found ? recorded.next_step - 1 : -1;
  if (request.until) last = std::min(last, *request.until);
  const std::int64_t from = std::max<std::int64_t>(0, last - window_steps);
  const auto in_window = [&](std::int64_t step) { return step >= from && step <= last; };

  const RobotModel& model = session.robot();
  const auto decode = [&](const live::HistoryRow& row, std::int64_t step) {
    return live::decode_row(row, step, request.robot, model, layout.control_period);
  };
  HistoryPart fine{std::lcm(request.decimation, layout.fine_stride), {}};
  for (const live::TierRow& r : recorded.fine)
    if (in_window(r.step) && r.step % fine.decimation == 0) fine.samples.push_back(decode(r.row, r.step));
  for (const StampedSample& s : ring)  // through the row as well: every part has the same precision
    if (in_window(s.sample.step) && s.sample.step % fine.decimation == 0)
      fine.samples.push_back(decode(live::encode_row(s.sample), s.sample.step));
  const std::int64_t fine_first = fine.samples.empty() ? last + 1 : fine.samples.front().sample.step;
  HistoryPart coarse{std::lcm(request.decimation, layout.coarse_stride), {}};
  for (const live::TierRow& r : recorded.coarse)
    if (in_window(r.step) && r.step < fine_first && r.step % coarse.decimation == 0)
      coarse.samples.push_back(decode(r.row, r.step));

  const std::size_t count = coarse.samples.size() + fine.samples.size();
  if (count > request.limit)
    throw ApiError(400, "invalid_field",
                   "the window holds " + std::to_string(count) + " samples (decimation " +
                       std::to_string(coarse.decimation) + " then " + std::to_string(fine.decimation) +
                       "), more than limit = " + std::to_string(request.limit) + " (at most " +
                       std::to_string(kMaxHistoryLimit) + "): raise limit or decimation, or shorten the window",
                   "query.limit");
  HistoryParts result{from, last + 1, {}};
  for (HistoryPart* p : {&coarse, &fine})
    if (!p->samples.empty()) result.parts.push_back(std::move(*p));
  return result;
}

json history_window(const live::LiveSession& session, const live::SessionHistory& history,
                    const HistoryWindowRequest& request) {
  const HistoryParts window = history_parts(session, history, request);
  std::vector<std::string> fields = request.fields;
  if (fields.empty())
    for (std::string_view f : live::kHistoryFields) fields.emplace_back(f);
  std::size_t count = 0;
  for (const HistoryPart& p : window.parts) count += p.samples.size();
  require_values_within(count, fields.size() + 2);
  json parts = json::array();
  for (const HistoryPart& p : window.parts) parts.push_back(part_json(p, fields));
  json names = json::array();
  for (std::string_view f : live::kHistoryFields)
    if (f == "step" || f == "robot" || std::find(fields.begin(), fields.end(), f) != fields.end()) names.push_back(f);
  return {{"robot", request.robot},        {"window", request.window}, {"from_step", window.from},
          {"next_step", window.next_step}, {"fields", names},          {"parts", std::move(parts)}};
}

HttpResponse history_response(const live::LiveSession& session, const live::SessionHistory& history,
                              const std::map<std::string, std::string>& query) {
  const auto robot = static_cast<live::RobotId>(query_integer(query, "robot", 0, 1'000'000'000, live::kMainRobot));
  const live::SessionState state = session.state();
  if (std::none_of(state.robots.begin(), state.robots.end(),
                   [&](const live::RobotStatus& s) { return s.robot == robot; }))
    throw ApiError(404, "not_found", "no robot " + std::to_string(robot), "query.robot");
  const auto limit = static_cast<std::size_t>(query_integer(query, "limit", 1, kMaxHistoryLimit, kHistoryDefaultLimit));
  const std::int64_t decimation = query_integer(query, "decimation", 1, 100000, 1);
  const std::string format = query.contains("format") ? query.at("format") : "json";
  if (format != "json" && format != "csv")
    throw ApiError(400, "invalid_field", "must be json or csv, got \"" + format + "\"", "query.format");
  const auto fields_it = query.find("fields");
  if (const auto window = query.find("window"); window != query.end()) {
    if (query.contains("since"))
      throw ApiError(400, "invalid_field", "give since (the ring's samples from a step) or window, not both",
                     "query.since");
    if (format == "csv")
      throw ApiError(400, "invalid_field", "a window's reply is JSON only: its parts name their decimation",
                     "query.format");
    HistoryWindowRequest w;
    w.robot = robot;
    w.window = parse_number_argument(window->second, "query.window", kMinHistoryWindow, kMaxHistoryWindow);
    w.decimation = decimation;
    w.limit = limit;
    if (query.contains("until")) w.until = query_integer(query, "until", 0, INT64_MAX / 2, 0);
    if (fields_it != query.end()) w.fields = query_fields(fields_it->second, live::kHistoryFields);
    const json body = history_window(session, history, w);
    HttpResponse response = json_response(200, body);
    response.headers = {{"X-Next-Step", std::to_string(body.at("next_step").get<std::int64_t>())}};
    return response;
  }
  if (query.contains("until"))
    throw ApiError(400, "invalid_field", "until ends a window: give window=S too", "query.until");
  const std::int64_t since = query_integer(query, "since", 0, INT64_MAX / 2, 0);
  std::vector<std::string> fields;
  if (fields_it != query.end()) {
    if (format == "csv")
      throw ApiError(400, "invalid_field", "fields selects JSON members; CSV has every column", "query.fields");
    fields = query_fields(fields_it->second, {});
  }

  std::vector<live::StampedSample> samples;
  const live::RingRead read = session.copy_since(robot, since, samples, limit * static_cast<std::size_t>(decimation));
  std::erase_if(samples, [&](const live::StampedSample& s) { return s.sample.step % decimation != 0; });
  require_values_within(samples.size(), fields.empty() ? kSampleFieldCount : fields.size() + 2);
  HttpResponse response;
  response.headers = {{"X-Next-Step", std::to_string(read.next_step)}, {"X-Missed", std::to_string(read.missed)}};
  if (format == "csv") {
    std::ostringstream csv;
    write_samples_csv_header(csv);
    for (const live::StampedSample& s : samples) write_samples_csv_row(csv, s);
    response.content_type = "text/csv; charset=utf-8";
    response.body = csv.str();
    return response;
  }
  json rows = json::array();
  for (const live::StampedSample& s : samples)
    rows.push_back(fields.empty() ? live::sample_json(s) : live::sample_json(s, fields));
  response.body =
      json{
          {"robot", robot}, {"since", since}, {"next_step", read.next_step}, {"missed", read.missed}, {"samples", rows}}
          .dump();
  return response;
}

}  // namespace psplab::net
