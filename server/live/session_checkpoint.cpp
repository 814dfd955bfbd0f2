#include "server/live/session_checkpoint.hpp"

#include <algorithm>
#include <cmath>

#include "server/io/action_json.hpp"
#include "server/io/checkpoint_json.hpp"
#include "server/io/json_input.hpp"

namespace psplab::live {

using nlohmann::json;

namespace {
constexpr std::int64_t kMaxRobotId = 1'000'000'000;  ///< ghost ids count up from 1 for the session's life

/// The timeline entries still to come, as a scenario file writes them ({"time", <action>: value}),
/// with "robot" when an entry targets a ghost.
json timeline_json(const ScenarioStart& forked) {
  json out = json::array();
  for (std::size_t k = 0; k < forked.timeline.size(); ++k) {
    const auto* apply = std::get_if<ApplyActions>(&forked.timeline[k]->command);
    if (!apply) throw CheckpointError("timeline[" + std::to_string(k) + "]", "is not a list of actions");
    json entry{{"time", forked.timeline_times[k]}};
    if (apply->robot != kMainRobot) entry["robot"] = apply->robot;
    for (const Action& a : apply->actions) entry[a.key] = a.value;
    out.push_back(std::move(entry));
  }
  return out;
}

/// Reads timeline_json()'s entries back, by time; each action parsed as a scenario's (its controller
/// params are checked again when it applies). An entry may be due already: it applies at the next step.
std::vector<std::pair<double, Command>> read_timeline(const json& j, const RobotModel& model) {
  if (!j.is_array()) throw InputError("timeline", "must be an array of timeline entries");
  std::vector<std::pair<double, Command>> out;
  double previous = 0;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string path = "timeline[" + std::to_string(k) + "]";
    if (!j[k].is_object()) throw InputError(path, "must be an object {\"time\": s, <action>: …}");
    const double time = read_number(required_field(j[k], "time", path), path + ".time", previous, 1e9);
    previous = time;
    ApplyActions apply;
    for (const auto& [key, value] : j[k].items()) {
      if (key == "time") continue;
      if (key == "robot") {
        apply.robot = static_cast<RobotId>(read_integer(value, path + ".robot", 1, kMaxRobotId));
        continue;
      }
      apply.actions.push_back(parse_action(key, value, path + "." + key, {&model, "", time}));
    }
    if (apply.actions.empty()) throw InputError(path, "needs at least one action beside \"time\"");
    out.emplace_back(time, std::move(apply));
  }
  return out;
}
}  // namespace

json session_checkpoint(const ScenarioStart& forked, const SessionState& state) {
  json robots = json::array();
  if (forked.main) robots.push_back({{"slot", 0}, {"simulation", checkpoint_to_json(forked.main->checkpoint())}});
  for (std::size_t k = 0; k < forked.ghosts.size(); ++k)
    if (forked.ghosts[k])
      robots.push_back({{"slot", k + 1},
                        {"robot", forked.ghost_ids[k]},
                        {"simulation", checkpoint_to_json(forked.ghosts[k]->checkpoint())}});
  return {{"version", kSessionCheckpointVersion},
          {"step", state.step},
          {"time", state.time},
          {"paused", state.paused},
          {"speed", std::isinf(state.speed) ? json("max") : json(state.speed)},
          {"scenario",
           {{"name", forked.info.name}, {"title", forked.info.title}, {"description", forked.info.description}}},
          {"trajectory", forked.trajectory},
          {"robots", std::move(robots)},
          {"next_ghost", forked.next_ghost},
          {"timeline", timeline_json(forked)}};
}

RestoredStart restore_session(const json& j, const std::shared_ptr<const RobotModel>& model) {
  if (!j.is_object()) throw InputError("", "must be a session checkpoint object");
  // "robot" of a ghost and "next_ghost" are optional: the files of psplab before they were kept renumber the
  // ghosts; without "timeline" (files before it was kept) nothing is pending
  require_keys(
      j, "",
      {"version", "step", "time", "paused", "speed", "scenario", "trajectory", "robots", "next_ghost", "timeline"});
  if (read_integer(required_field(j, "version", ""), "version", kSessionCheckpointVersion, kSessionCheckpointVersion) !=
      kSessionCheckpointVersion)
    throw InputError("version", "must be " + std::to_string(kSessionCheckpointVersion));
  RestoredStart out;
  out.step = read_integer(required_field(j, "step", ""), "step", 0, INT64_MAX);
  out.paused = read_bool(required_field(j, "paused", ""), "paused");
  const json& speed = required_field(j, "speed", "");
  out.speed = speed == "max" ? kUnlimitedSpeed : read_number(speed, "speed", kMinSpeed, kMaxSpeed);
  const json& info = required_field(j, "scenario", "");
  require_keys(info, "scenario", {"name", "title", "description"});
  out.start.info = {read_string(required_field(info, "name", "scenario"), "scenario.name"),
                    read_string(required_field(info, "title", "scenario"), "scenario.title"),
                    read_string(required_field(info, "description", "scenario"), "scenario.description")};
  out.start.trajectory = required_field(j, "trajectory", "");
  if (!out.start.trajectory.is_object()) throw InputError("trajectory", "must be a trajectory object");
  const json& robots = required_field(j, "robots", "");
  if (!robots.is_array() || robots.empty() || robots.size() > 1 + kMaxGhosts)
    throw InputError("robots", "must be an array of 1 to " + std::to_string(1 + kMaxGhosts) + " robots");
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::string path = "robots[" + std::to_string(k) + "]";
    require_keys(robots[k], path, {"slot", "robot", "simulation"});
    const auto slot = read_integer(required_field(robots[k], "slot", path), path + ".slot", 0, kMaxGhosts);
    if ((k == 0) != (slot == 0)) throw InputError(path + ".slot", "the main robot (slot 0) comes first, once");
    if (slot > 0 && robots[k].contains("robot"))
      out.start.ghost_ids[static_cast<std::size_t>(slot - 1)] =
          static_cast<RobotId>(read_integer(robots[k]["robot"], path + ".robot", 1, kMaxRobotId));
    std::optional<Simulation>& into = slot == 0 ? out.start.main : out.start.ghosts[static_cast<std::size_t>(slot - 1)];
    if (into) throw InputError(path + ".slot", "slot " + std::to_string(slot) + " is given twice");
    into.emplace(model, checkpoint_from_json(required_field(robots[k], "simulation", path), path + ".simulation"));
  }
  RobotId above = 1;  // the next ghost's id is above every ghost's
  for (const RobotId id : out.start.ghost_ids) above = std::max(above, id + 1);
  out.start.next_ghost = j.contains("next_ghost")
                             ? static_cast<RobotId>(read_integer(j["next_ghost"], "next_ghost", above, kMaxRobotId))
                             : above;
  if (out.start.main->steps() != out.step)
    throw InputError("step", "must be the main robot's step count (" + std::to_string(out.start.main->steps()) + ")");
  if (j.contains("timeline")) set_timeline(out.start, read_timeline(j["timeline"], *model));
  return out;
}

}  // namespace psplab::live
