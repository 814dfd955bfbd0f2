#pragma once
// Scenario files for headless runs (`psplab run`): robot overrides, trajectory, controller and
// gains, duration, a timeline of changes and disturbances, and what to report. Parsing validates
// everything up front; each error names the JSON field, its value and the allowed range.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "server/io/action_json.hpp"

namespace psplab {

/// A named analysis window [from, to] of simulated time.
struct ReportWindow {
  std::string name;
  double from = 0;  ///< [s]
  double to = 0;    ///< [s]
};

/// One timeline entry: a change applied at the first step with time ≥ `time`.
struct TimedChange {
  double time = 0;  ///< [s]
  Action action;    ///< what to apply (its key, JSON value and engine changes)
};

/// How the controller starts (paper §V warm start).
struct WarmStart {
  double learn_for = 0;                         ///< > 0: learn the rules in a cold run of this length [s]
  std::optional<std::array<RuleSet, 3>> rules;  ///< or: rules read from a file
  bool reset_integral = true;                   ///< start with ∫e = 0 (the paper §V warm start)
};

/// A parsed, validated scenario.
struct Scenario {
  std::string name;
  std::string title;  ///< a short label for menus (the live server's demos)
  std::string description;
  double duration = 8.0;  ///< [s]
  std::shared_ptr<const RobotModel> robot;
  SimulationConfig simulation;
  std::shared_ptr<const Trajectory> trajectory;
  std::string controller = "dgfnc";
  std::vector<std::pair<std::string, double>> controller_params;  ///< applied to all joints, in order
  WarmStart warm_start;
  std::vector<TimedChange> timeline;
  std::vector<ControllerChoice> ghosts;  ///< comparison robots (server/io/scenario_ghosts.hpp)
  int decimation = 10;                   ///< write every n-th sample to samples.csv
  std::vector<ReportWindow> windows;
  double recovery_threshold = 2e-5;  ///< [m] tool error counted as "recovered" below it
};

/// The "simulation" object of a scenario: {"control_period", "substeps", "one_step", "integrator",
/// "loop_timing", "noise_seed", "loop_time_base", "loop_time_per_rule"}, each optional
/// (SimulationConfig's default).
/// Throws InputError naming the field.
SimulationConfig parse_simulation_config(const nlohmann::json& j, const std::string& path);
/// Every field of `config` in that format.
nlohmann::json simulation_config_json(const SimulationConfig& config);

/// Parses a scenario from JSON; `base_dir` resolves relative file paths. Throws InputError.
Scenario parse_scenario(const nlohmann::json& j, const std::filesystem::path& base_dir);
/// Reads and parses a scenario file, with its controller switched to `preset` when given (a preset of
/// the file's controller kind, e.g. "paper"). Throws InputError.
Scenario load_scenario(const std::filesystem::path& file, const std::optional<std::string>& preset = std::nullopt);

}  // namespace psplab
