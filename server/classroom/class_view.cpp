// Classroom: the figures of the teacher's view (GET /api/v1/sessions, the class socket).
#include <algorithm>
#include <cmath>

#include "server/classroom/classroom.hpp"
#include "server/live/live_json.hpp"

namespace psplab::classroom {

using nlohmann::json;

namespace {

constexpr double kErrorWindow = 5.0;  // [s] of simulated time behind the tool-error RMS of the list
constexpr double kPathWindow = 4.0;   // [s] of the class view's tool path …
constexpr int kPathPoints = 40;       // … as this many points

}  // namespace

json Classroom::describe(const Member& member, bool with_path) const {
  live::LiveSession& session = *member.session;
  const live::SessionState state = session.state();
  const auto view = session.view();
  const double period = view->simulation.control_period;
  // From the session's history (the recorder's rows, at most a poll behind the loop): no copies.
  const auto steps_of = [period](double seconds) { return static_cast<std::int64_t>(std::llround(seconds / period)); };
  const std::int64_t path_from = state.step - steps_of(kPathWindow);
  const std::int64_t path_stride = std::max<std::int64_t>(1, steps_of(kPathWindow) / kPathPoints);
  double sum_sq = 0;
  std::size_t rows = 0;
  live::HistoryRow last;
  json path = json::array();
  member.history->for_each_fine(
      live::kMainRobot, state.step - steps_of(kErrorWindow), [&](std::int64_t step, const live::HistoryRow& row) {
        sum_sq += static_cast<double>(row.tool_error) * row.tool_error;
        ++rows;
        last = row;
        if (with_path && step >= path_from && step % path_stride == 0) {
          const auto tip = live::decode_row(row, step, live::kMainRobot, session.robot(), period).sample.tool_actual;
          path.push_back({tip.x(), tip.y()});
        }
      });
  const live::RobotView& main = view->robots.front();
  json entry = {
      {"id", member.id},
      {"name", member.name},
      {"clients", member.attachment ? member.attachment->clients() : 0},
      {"step", state.step},
      {"time", state.time},
      {"paused", state.paused},
      {"tool_error_rms_mm", rows == 0 ? json(nullptr) : json(1e3 * std::sqrt(sum_sq / static_cast<double>(rows)))},
      {"rules", rows == 0 ? json(nullptr) : json::array({last.rules[0], last.rules[1], last.rules[2]})},
      {"controller", live::controller_json(main.controller)},
      {"ghosts", view->robots.size() - 1},
      {"fault", main.fault.empty() ? json(nullptr) : json(main.fault)}};
  if (with_path) entry["path"] = std::move(path);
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
