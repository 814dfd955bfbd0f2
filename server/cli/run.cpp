#include "server/cli/run.hpp"

#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

#include "server/batch/ghost_runs.hpp"
#include "server/batch/scenario_run.hpp"
#include "server/cli/exit_code.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"

namespace psplab {

using nlohmann::json;

int cmd_run(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"out", "preset"});
  if (opts.positional().size() != 1) throw InputError("SCENARIO.json", "run takes exactly one scenario file");
  const Scenario scenario = load_scenario(opts.positional()[0], opts.get("preset"));
  const auto dir = opts.get("out");
  const auto out_dir = dir ? std::optional<std::filesystem::path>(*dir) : std::nullopt;
  json summary = run_scenario(scenario, out_dir);
  const auto trim = [](json& s) {
    s.erase("changes");
    s["rules"].erase("over_time");
  };
  trim(summary);
  if (!scenario.ghosts.empty()) {
    summary["ghosts"] = run_ghosts(scenario, out_dir);
    for (json& ghost : summary["ghosts"]) trim(ghost["summary"]);
  }
  out << summary.dump(2) << "\n";
  return summary["completed"].get<bool>() ? 0 : exit_code::unreachable;
}

}  // namespace psplab
