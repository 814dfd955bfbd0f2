#include "server/net/history_window.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "server/live/history_row.hpp"
#include "server/live/live_json.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

/// One part of the reply: samples at one decimation.
struct Part {
  std::int64_t decimation = 1;
  std::vector<StampedSample> samples;
};

json part_json(const Part& p, const std::vector<std::string>& fields) {
  json samples = json::array();
  for (const StampedSample& s : p.samples) samples.push_back(live::sample_json(s, fields));
  return {{"decimation", p.decimation},
          {"from_step", p.samples.front().sample.step},
          {"to_step", p.samples.back().sample.step},
          {"samples", std::move(samples)}};
}

}  // namespace

json history_window(const live::LiveSession& session, const live::SessionHistory& history,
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
  Part fine{std::lcm(request.decimation, layout.fine_stride), {}};
  for (const live::TierRow& r : recorded.fine)
    if (in_window(r.step) && r.step % fine.decimation == 0) fine.samples.push_back(decode(r.row, r.step));
  for (const StampedSample& s : ring)  // through the row as well: every part has the same precision
    if (in_window(s.sample.step) && s.sample.step % fine.decimation == 0)
      fine.samples.push_back(decode(live::encode_row(s.sample), s.sample.step));
  const std::int64_t fine_first = fine.samples.empty() ? last + 1 : fine.samples.front().sample.step;
  Part coarse{std::lcm(request.decimation, layout.coarse_stride), {}};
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
  std::vector<std::string> fields = request.fields;
  if (fields.empty())
    for (std::string_view f : live::kHistoryFields) fields.emplace_back(f);
  json parts = json::array();
  for (const Part* p : {&coarse, &fine})
    if (!p->samples.empty()) parts.push_back(part_json(*p, fields));
  json names = json::array();
  for (std::string_view f : live::kHistoryFields)
    if (f == "step" || f == "robot" || std::find(fields.begin(), fields.end(), f) != fields.end()) names.push_back(f);
  return {{"robot", request.robot}, {"window", request.window}, {"from_step", from},
          {"next_step", last + 1},    {"fields", names},           {"parts", std::move(parts)}};
}

}  // namespace psplab::net
