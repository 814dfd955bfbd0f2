#include "server/batch/ghost_runs.hpp"

#include <algorithm>

#include "server/batch/scenario_run.hpp"

namespace psplab {

Scenario ghost_scenario(const Scenario& s, std::size_t k) {
  const ControllerChoice& ghost = s.ghosts.at(k);
  Scenario g = s;
  g.name = s.name + "-ghost-" + std::to_string(k + 1);
  g.controller = ghost.kind;
  g.controller_params = ghost.params;
  g.warm_start = WarmStart{};
  g.ghosts.clear();
  std::erase_if(g.timeline, [](const TimedChange& tc) { return is_controller_action(tc.action); });
  return g;
}

nlohmann::json run_ghosts(const Scenario& s, const std::optional<std::filesystem::path>& out_dir) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t k = 0; k < s.ghosts.size(); ++k) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, value] : s.ghosts[k].params) params[name] = value;
    std::optional<std::filesystem::path> dir;
    if (out_dir) dir = *out_dir / ("ghost-" + std::to_string(k + 1));
    runs.push_back({{"ghost", k + 1},
                    {"controller", {{"kind", s.ghosts[k].kind}, {"params", params}}},
                    {"summary", run_scenario(ghost_scenario(s, k), dir, {}, static_cast<int>(k + 1))}});
  }
  return runs;
}

}  // namespace psplab
