#include "server/io/scenario_ghosts.hpp"

#include "server/io/json_input.hpp"

namespace psplab {

std::vector<ControllerChoice> parse_scenario_ghosts(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path, "must be an array of {\"controller\": {\"kind\", \"params\"?}}");
  if (j.size() > kMaxScenarioGhosts)
    throw InputError(path,
                     "at most " + std::to_string(kMaxScenarioGhosts) + " ghosts, got " + std::to_string(j.size()));
  std::vector<ControllerChoice> ghosts;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    require_keys(j[i], at, {"controller"});
    ghosts.push_back(parse_controller_choice(required_field(j[i], "controller", at), join_path(at, "controller")));
  }
  return ghosts;
}

}  // namespace psplab
