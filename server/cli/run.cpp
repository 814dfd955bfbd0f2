#include "server/cli/run.hpp"

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "server/batch/ghost_runs.hpp"
#include "server/batch/scenario_run.hpp"
#include "server/classroom/library.hpp"
#include "server/cli/exit_code.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"
#include "server/io/rules_json.hpp"
#include "server/store/store.hpp"

namespace psplab {

using nlohmann::json;

namespace {

/// The store of --data (default ./psplab-data), opened before the run: a folder a server holds (its
/// lock), a corrupt or newer file stops the run before it runs, naming the file.
std::unique_ptr<store::Store> open_library(const CliOptions& opts) {
  try {
    return std::make_unique<store::Store>(opts.get("data").value_or("psplab-data"));
  } catch (const store::StoreError& e) {
    throw InputError("--data", std::string(e.what()) +
                                   " (a running psplab serve holds its store: stop it, or save through its library, "
                                   "POST /api/v1/library/runs)");
  }
}

/// Refuses a save that would take the library's runs or rule sets past kMaxLibraryEntries (a save
/// of a name it holds replaces that entry).
void check_room(store::Store& library, const std::string& name) {
  for (const store::LibraryKind kind : {store::LibraryKind::run, store::LibraryKind::rules})
    if (!library.library_find(kind, name) && library.library(kind).size() >= classroom::kMaxLibraryEntries)
      throw InputError("--save", library.file().string() + " holds " + std::to_string(classroom::kMaxLibraryEntries) +
                                     " " + std::string(store::library_kind_name(kind)) +
                                     " already, the most it keeps: delete one first (DELETE /api/v1/library/" +
                                     std::string(store::library_kind_name(kind)) + "/{id})");
}

/// The scenario file as this run ran it, in a form a live session loads (POST /session/scenario
/// reads no server file): --preset's controller, and a warm start from a rules file as the rules
/// themselves in a timeline entry at t = 0 (their integral reset when the warm start says so).
json saved_scenario(const std::string& file, const Scenario& scenario, const std::optional<std::string>& preset) {
  json j = read_json_file(file, "scenario");
  if (preset && j["controller"].is_object()) j["controller"]["preset"] = *preset;
  if (j.contains("warm_start") && j["warm_start"].contains("rules_file") && scenario.warm_start.rules) {
    std::array<RuleSet, 3> rules = *scenario.warm_start.rules;
    if (scenario.warm_start.reset_integral)
      for (RuleSet& r : rules) r.integral = 0.0;
    j.erase("warm_start");
    json& timeline = j["timeline"];
    if (!timeline.is_array()) timeline = json::array();
    timeline.insert(timeline.begin(), json{{"time", 0}, {"rules", rule_sets_to_json(rules)}});
  }
  return j;
}

}  // namespace

int cmd_run(std::span<const std::string> args, std::ostream& out) {
  const CliOptions opts(args, {"out", "preset", "save", "data"});
  if (opts.positional().size() != 1) throw InputError("SCENARIO.json", "run takes exactly one scenario file");
  const std::optional<std::string> save = opts.get("save");
  if (opts.get("data") && !save) throw InputError("--data", "is the store of --save NAME: give --save too");
  const std::string name = save ? classroom::library_entry_name(*save, "--save") : "";
  const std::unique_ptr<store::Store> library = save ? open_library(opts) : nullptr;
  if (library) check_room(*library, name);
  const std::string& file = opts.positional()[0];
  const Scenario scenario = load_scenario(file, opts.get("preset"));
  const auto dir = opts.get("out");
  const auto out_dir = dir ? std::optional<std::filesystem::path>(*dir) : std::nullopt;
  std::array<RuleSet, 3> final_rules;
  json summary = run_scenario(scenario, out_dir, {}, 0, &final_rules);
  const auto trim = [](json& s) {
    s.erase("changes");
    s["rules"].erase("over_time");
  };
  trim(summary);
  if (!scenario.ghosts.empty()) {
    summary["ghosts"] = run_ghosts(scenario, out_dir);
    for (json& ghost : summary["ghosts"]) trim(ghost["summary"]);
  }
  if (library) {  // the scenario as run (with --preset's controller) and its score; the rules it learned
    const json file_json = saved_scenario(file, scenario, opts.get("preset"));
    const std::string source = "psplab run " + file + (opts.get("preset") ? " --preset " + *opts.get("preset") : "");
    const json kept = {{"score", summary["score"]},
                       {"completed", summary["completed"]},
                       {"steps", summary["steps"]},
                       {"fault", summary["fault"]},
                       {"rules", summary["rules"]["final"]}};
    const auto [run_id, rules_id] = library->put_run_with_rules(
        {name, source, file_json.dump(), kept.dump()}, {name, source, rule_sets_to_json(final_rules).dump(), {}});
    summary["saved"] = {{"data", library->file().string()}, {"name", name}, {"run", run_id}, {"rules", rules_id}};
  }
  out << summary.dump(2) << "\n";
  return summary["completed"].get<bool>() ? 0 : exit_code::unreachable;
}

}  // namespace psplab
