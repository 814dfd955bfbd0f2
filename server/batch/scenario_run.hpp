#pragma once
// Runs a parsed scenario headless and reports it: samples.csv (decimated), summary.json (with the
// run's "score", server/batch/run_score.hpp) and rules.json (the final rules, loadable as a warm
// start) in the output folder.
#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "server/io/scenario.hpp"

namespace psplab {

/// Sees every step of a run: the simulation just after the step (its last_sample() and controllers).
using StepObserver = std::function<void(const Simulation&)>;

/// Runs `scenario` to its duration (or to a fault). Writes the files when `out_dir` is given
/// (creating it), calls `observe` after every step when given, and returns the summary. `robot` is
/// whose run it is (0 = main robot, k = ghost k): samples.csv's `robot` column. `final_rules`, when
/// given, gets the rules of the three joints at the end (what rules.json holds).
nlohmann::json run_scenario(const Scenario& scenario, const std::optional<std::filesystem::path>& out_dir,
                            const StepObserver& observe = {}, int robot = 0,
                            std::array<RuleSet, 3>* final_rules = nullptr);

/// Builds the simulation of a scenario at t = 0: config, controller and params, warm start, timeline.
Simulation make_simulation(const Scenario& scenario, std::vector<ChangeRecord>* changes = nullptr);

}  // namespace psplab
