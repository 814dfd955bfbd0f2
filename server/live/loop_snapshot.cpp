#include "server/live/loop_snapshot.hpp"

#include <stdexcept>

namespace psplab::live {

void take_snapshot(const Simulation& sim, RobotId id, RobotSnapshot& out) {
  out.present = true;
  out.robot = id;
  out.kind = sim.controller(0).kind();
  for (std::size_t j = 0; j < 3; ++j) {
    const JointController& c = sim.controller(static_cast<int>(j));
    out.specs[j] = c.param_specs();
    if (out.specs[j].size() > kMaxControllerParams)
      throw std::length_error("controller '" + std::string(out.kind) + "' has more than " +
                              std::to_string(kMaxControllerParams) + " parameters");
    for (std::size_t k = 0; k < out.specs[j].size(); ++k) out.values[j][k] = c.param_at(k);
  }
  out.fault = sim.fault().value_or(Fault::none);
  out.limit = sim.fault_limit();
  out.steps = sim.steps();
  out.time = sim.time();
}

std::array<RuleSet, 3> rule_sets(const Simulation& sim) {
  std::array<RuleSet, 3> sets;
  for (std::size_t j = 0; j < 3; ++j) sets[j] = sim.controller(static_cast<int>(j)).export_rules();
  return sets;
}

ControllerView controller_view(const RobotSnapshot& robot) {
  ControllerView v;
  v.kind = std::string(robot.kind);
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t k = 0; k < robot.specs[j].size(); ++k)
      v.params[j].emplace_back(std::string(robot.specs[j][k].name), robot.values[j][k]);
  return v;
}

}  // namespace psplab::live
