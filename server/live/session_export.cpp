#include "server/live/session_export.hpp"

#include <algorithm>

#include "server/live/live_json.hpp"
#include "server/io/robot_json.hpp"
#include "server/io/rules_json.hpp"

namespace psplab::live {

using nlohmann::json;

json export_baseline(const Simulation& main, const json& trajectory) {
  json timeline = json::array();
  std::array<RuleSet, 3> rules;
  bool warm = false;
  for (int j = 0; j < 3; ++j) {
    const JointController& c = main.controller(j);
    json params = json::object();
    for (const ParamSpec& spec : c.param_specs()) params[std::string(spec.name)] = c.param(spec.name);
    timeline.push_back({{"time", 0.0}, {"controller", {{"params", params}, {"joint", j}}}});
    rules[j] = c.export_rules();
    warm = warm || !rules[j].rules.empty() || rules[j].integral != 0.0;
  }
  if (warm) timeline.push_back({{"time", 0.0}, {"rules", rule_sets_to_json(rules)}});
  return {{"robot", robot_to_json(main.model().params())},
          {"simulation", simulation_config_json(main.config())},
          {"trajectory", trajectory},
          {"controller", {{"kind", main.controller(0).kind()}}},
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
