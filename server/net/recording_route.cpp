#include "server/net/recording_route.hpp"

#include <algorithm>
#include <sstream>

#include "server/io/json_input.hpp"
#include "server/io/recording_mcap.hpp"
#include "server/live/history_row.hpp"
#include "server/net/api_error.hpp"
#include "server/net/history_window.hpp"

namespace psplab::net {
namespace {

/// "100 from step 0; 1 from step 4300": the decimation of each part, oldest first.
std::string decimations(const HistoryParts& window) {
  std::string text;
  for (const HistoryPart& p : window.parts)
    text += (text.empty() ? "" : "; ") + std::to_string(p.decimation) + " from step " +
            std::to_string(p.samples.front().sample.step);
  return text;
}

}  // namespace

int log_level(live::EventKind kind) {
  switch (kind) {
    case live::EventKind::fault:
    case live::EventKind::events_lost: return 4;
    case live::EventKind::disturbance_started:
    case live::EventKind::disturbance_ended:
    case live::EventKind::hard_stop: return 3;
    default: return 2;
  }
}

RecordingRequest recording_request(const std::map<std::string, std::string>& query) {
  RecordingRequest r;
  if (const auto it = query.find("window"); it != query.end())
    r.window = parse_number_argument(it->second, "query.window", kMinHistoryWindow, kMaxHistoryWindow);
  if (const auto it = query.find("decimation"); it != query.end())
    r.decimation = parse_integer_argument(it->second, "query.decimation", 1, 100000);
  return r;
}

HttpResponse recording_response(const live::LiveSession& session, const live::SessionHistory& history,
                                const RecordingRequest& asked) {
  HistoryWindowRequest request;
  request.window = asked.window;
  request.decimation = asked.decimation;
  request.limit = kMaxHistoryLimit;

  std::vector<std::string_view> fields(live::kHistoryFields.begin(), live::kHistoryFields.end());
  std::ostringstream out;
  RecordingWriter recording(out, session.robot(), fields);
  std::vector<const StampedSample*> samples;  // every robot's, in step order
  std::vector<HistoryParts> windows;
  for (const live::RobotStatus& r : session.state().robots) {
    request.robot = r.robot;
    windows.push_back(history_parts(session, history, request));
    const std::map<std::string, std::string> metadata = {
        {"decimation", decimations(windows.back())},
        {"control_period", std::to_string(history.layout().control_period) + " s"}};
    recording.add_robot(r.robot, metadata);
  }
  for (const HistoryParts& w : windows)
    for (const HistoryPart& p : w.parts)
      for (const StampedSample& s : p.samples) samples.push_back(&s);
  if (samples.size() > kMaxRecordingSamples)
    throw ApiError(400, "invalid_field",
                   "the window holds " + std::to_string(samples.size()) + " samples of " +
                       std::to_string(windows.size()) + " robots, more than " + std::to_string(kMaxRecordingSamples) +
                       ": shorten the window or raise decimation",
                   "query.window");
  std::stable_sort(samples.begin(), samples.end(),
                   [](const StampedSample* a, const StampedSample* b) { return a->sample.step < b->sample.step; });
  const live::EventBatch events = session.events_since(1);
  auto event = events.events.begin();  // from the current run's start (a reset starts the steps over)
  for (auto e = events.events.begin(); e != events.events.end(); ++e)
    if (e->kind == live::EventKind::reset || e->kind == live::EventKind::scenario_loaded) event = e;
  const auto add_events_before = [&](std::int64_t step) {  // the events of the window, in step order
    for (; event != events.events.end() && event->step < step; ++event)
      if (!samples.empty() && event->step >= samples.front()->sample.step)
        recording.add_event(event->time, log_level(event->kind), live::to_string(event->kind), event->description);
  };
  for (const StampedSample* s : samples) {
    add_events_before(s->sample.step + 1);
    recording.add_sample(*s);
  }
  recording.finish();
  HttpResponse response;
  response.content_type = "application/octet-stream";
  response.headers = {{"Content-Disposition", "attachment; filename=\"psplab-" + session.id() + ".mcap\""}};
  response.body = std::move(out).str();
  return response;
}

}  // namespace psplab::net
