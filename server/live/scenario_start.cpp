#include "server/live/scenario_start.hpp"

#include <algorithm>
#include <sstream>

#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/scenario_ghosts.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

static_assert(kMaxScenarioGhosts == static_cast<std::size_t>(kMaxGhosts),
              "a scenario's ghosts must fit the live session");

constexpr double kLiveDuration = 604800.0;  // a week: the parser's longest; a live session ignores it
constexpr const char* kRestart = "; another one needs a restart: psplab serve --scenario FILE";

/// A number as the other input errors write it (0.5, 60, 1e-05); other JSON as JSON.
std::string text(const json& value) {
  if (!value.is_number()) return value.dump();
  std::ostringstream os;
  os << value.get<double>();
  return os.str();
}

/// Refuses what a running session cannot change or a posted body must not do.
void check_posted(const Scenario& s, const Scenario& running) {
  const json mine = robot_to_json(s.robot->params()), theirs = robot_to_json(running.robot->params());
  for (const auto& [name, value] : theirs.items())
    if (mine[name] != value)
      throw InputError("robot." + name, "the live session's robot has " + name + " = " + text(value) + ", got " +
                                            text(mine[name]) + kRestart);
  if (s.simulation.control_period != running.simulation.control_period)
    throw InputError("simulation.control_period", "must be the live session's " +
                                                      text(running.simulation.control_period) + " s, got " +
                                                      text(s.simulation.control_period) + kRestart);
  // The robot budget was measured with the server's integration: periods in one step where they can be
  // (at most `substeps` times dearer otherwise), so a posted scenario may not turn that off.
  if (s.simulation.one_step != running.simulation.one_step)
    throw InputError("simulation.one_step", std::string("must be the live session's ") +
                                                (running.simulation.one_step ? "true" : "false") + kRestart);
  if (s.warm_start.learn_for > kMaxPostedLearnFor)
    throw InputError("warm_start.learn_for", "a posted scenario may learn for at most " + text(kMaxPostedLearnFor) +
                                                 " s, got " + text(s.warm_start.learn_for));
}

}  // namespace

Scenario parse_live_scenario(const json& scenario, const LiveScenarioRules& rules) {
  if (!scenario.is_object()) throw InputError("scenario", "must be a JSON object, got " + scenario.dump());
  if (rules.running)
    if (const auto ws = scenario.find("warm_start");
        ws != scenario.end() && ws->is_object() && ws->contains("rules_file"))
      throw InputError("warm_start.rules_file",
                       "a posted scenario cannot read files on the server: give the rules as a timeline entry "
                       "{\"time\": 0, \"rules\": [3 rule sets]}, or learn them with learn_for");
  json j = scenario;
  if (!j.contains("duration")) j["duration"] = kLiveDuration;
  Scenario s = parse_scenario(j, rules.base_dir);
  if (rules.loop_timing) s.simulation.loop_timing = *rules.loop_timing;
  if (rules.running) check_posted(s, *rules.running);
  return s;
}

Simulation make_ghost(const Simulation& main, const std::string& kind,
                      const std::vector<std::pair<std::string, double>>& params) {
  Simulation ghost(main);
  ghost.apply(SetController{kind});
  for (const auto& [name, value] : params) ghost.apply(SetControllerParam{name, value, -1});
  return ghost;
}

ScenarioStart prepare_start(const Scenario& scenario, json trajectory) {
  ScenarioStart start;
  start.info = {scenario.name, scenario.title, scenario.description};
  start.trajectory = std::move(trajectory);
  Scenario cold = scenario;
  cold.timeline.clear();  // applied as commands
  start.main.emplace(make_simulation(cold));
  for (std::size_t k = 0; k < scenario.ghosts.size(); ++k) {
    const ControllerChoice& g = scenario.ghosts[k];
    try {
      start.ghosts[k].emplace(make_ghost(*start.main, g.kind, g.params));
    } catch (const std::invalid_argument& e) {
      throw InputError("ghosts[" + std::to_string(k) + "].controller", e.what());
    }
  }
  std::vector<const TimedChange*> entries;
  for (const TimedChange& tc : scenario.timeline) entries.push_back(&tc);
  std::stable_sort(entries.begin(), entries.end(), [](const auto* a, const auto* b) { return a->time < b->time; });
  std::vector<std::pair<double, Command>> timeline;
  for (const TimedChange* tc : entries) timeline.emplace_back(tc->time, ApplyActions{{tc->action}, kMainRobot});
  set_timeline(start, timeline);
  return start;
}

std::size_t robot_count(const ScenarioStart& start) {
  return (start.main ? 1 : 0) + static_cast<std::size_t>(std::count_if(start.ghosts.begin(), start.ghosts.end(),
                                                                       [](const auto& g) { return g.has_value(); }));
}

void set_timeline(ScenarioStart& start, const std::vector<std::pair<double, Command>>& entries) {
  start.timeline.clear();
  start.timeline_times.clear();
  for (const auto& [time, command] : entries) {
    auto p = std::make_unique<PendingCommand>();
    p->command = command;
    p->from_timeline = true;
    start.timeline.push_back(std::move(p));
    start.timeline_times.push_back(time);
  }
}

}  // namespace psplab::live
