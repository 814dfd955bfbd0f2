#include "server/live/session_export.hpp"

#include <algorithm>

#include "server/io/robot_json.hpp"
#include "server/io/rules_json.hpp"
#include "server/io/scenario.hpp"
#include "server/live/live_json.hpp"

namespace psplab::live {

using nlohmann::json;

json export_baseline(const RobotParams& robot, const SimulationConfig& simulation, const json& trajectory,
                     const ControllerView& controller, const std::array<RuleSet, 3>& warm_start) {
  json timeline = json::array();
  bool warm = false;
  for (std::size_t j = 0; j < 3; ++j) {
    json params = json::object();
    for (const auto& [name, value] : controller.params[j]) params[name] = value;
    timeline.push_back({{"time", 0.0}, {"controller", {{"params", params}, {"joint", j}}}});
    warm = warm || !warm_start[j].rules.empty() || warm_start[j].integral != 0.0;
  }
  if (warm) timeline.push_back({{"time", 0.0}, {"rules", rule_sets_to_json(warm_start)}});
  return {{"robot", robot_to_json(robot)},
          {"simulation", simulation_config_json(simulation)},
          {"trajectory", trajectory},
          {"controller", {{"kind", controller.kind}}},
          {"timeline", timeline}};
}

void SessionRecord::restart(json baseline) {
  baseline_ = std::move(baseline);
  entries_ = json::array();
}

void SessionRecord::add(std::int64_t step, double control_period, const std::vector<Action>& actions, RobotId robot) {
  const double time = static_cast<double>(step) * control_period;  // exactly the simulation's clock
  for (const Action& a : actions)
    if (robot == kMainRobot || !is_controller_action(a)) entries_.push_back({{"time", time}, {a.key, a.value}});
}

json SessionRecord::scenario(std::int64_t steps, double control_period, const std::string& name) const {
  json s = baseline_;
  s["name"] = name;
  s["description"] = "live session exported after " + std::to_string(steps) + " steps";
  s["duration"] = std::max(static_cast<double>(steps) * control_period, 1e-3);
  for (const json& e : entries_) s["timeline"].push_back(e);
  return s;
}

}  // namespace psplab::live
