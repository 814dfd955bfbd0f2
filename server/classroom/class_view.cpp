// Classroom: the figures of the teacher's view (GET /api/v1/sessions, the class socket).
#include <cmath>

#include "server/classroom/classroom.hpp"
#include "server/live/live_json.hpp"

namespace psplab::classroom {

using nlohmann::json;

namespace {

constexpr double kErrorWindow = 5.0;        // [s] of simulated time behind the tool-error RMS of the list
constexpr std::size_t kPathSamples = 4000;  // the class view's tool path: the last 4 s at 1 kHz …
constexpr std::size_t kPathPoints = 40;     // … as this many points

}  // namespace

json Classroom::describe(const Member& member, bool with_path) const {
  live::LiveSession& session = *member.session;
  const live::SessionState state = session.state();
  const auto view = session.view();
  const double period = view->simulation.control_period;
  std::vector<live::StampedSample> recent;
  session.copy_since(live::kMainRobot, state.step - static_cast<std::int64_t>(kErrorWindow / period), recent);
  double sum_sq = 0;
  for (const live::StampedSample& s : recent) sum_sq += s.sample.tool_error * s.sample.tool_error;
  json rules = nullptr;
  if (!recent.empty())
    rules = json::array({recent.back().sample.rules[0], recent.back().sample.rules[1], recent.back().sample.rules[2]});
  const live::RobotView& main = view->robots.front();
  json entry = {{"id", member.id},
                {"name", member.name},
                {"clients", member.attachment ? member.attachment->clients() : 0},
                {"step", state.step},
                {"time", state.time},
                {"paused", state.paused},
                {"tool_error_rms_mm",
                 recent.empty() ? json(nullptr) : json(1e3 * std::sqrt(sum_sq / static_cast<double>(recent.size())))},
                {"rules", rules},
                {"controller", live::controller_json(main.controller)},
                {"ghosts", view->robots.size() - 1},
                {"fault", main.fault.empty() ? json(nullptr) : json(main.fault)}};
  if (with_path) {
    json path = json::array();
    const std::size_t from = recent.size() > kPathSamples ? recent.size() - kPathSamples : 0;
    for (std::size_t k = from; k < recent.size(); k += kPathSamples / kPathPoints)
      path.push_back({recent[k].sample.tool_actual.x(), recent[k].sample.tool_actual.y()});
    entry["path"] = std::move(path);
  }
  return entry;
}

json Classroom::list(bool with_paths) const {
  json out = json::array();
  for (const Member& m : all()) out.push_back(describe(m, with_paths));
  return out;
}

std::string Classroom::class_message() const {
  return json{{"type", "class"}, {"gains_locked", locked()}, {"sessions", list(true)}}.dump();
}

}  // namespace psplab::classroom
