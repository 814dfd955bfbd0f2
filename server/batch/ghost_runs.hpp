#pragma once
// The ghosts of a scenario (server/io/scenario_ghosts.hpp) run headless by `psplab run`: each one as
// the live session steps it beside the main robot, so its summary compares with the main run's.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "server/io/scenario.hpp"

namespace psplab {

/// Ghost `k` of `s` as a scenario of its own: the ghost's controller and params, no warm start,
/// and the timeline without its controller actions (controller, controller_param, rules), which
/// in a live session reach the main robot only. Everything else (robot, simulation, trajectory,
/// the other timeline entries, output) is the main scenario's.
Scenario ghost_scenario(const Scenario& s, std::size_t k);

/// Runs every ghost of `s` (run_scenario() on ghost_scenario()) and returns
/// [{"ghost": k + 1, "controller": {"kind", "params"}, "summary": run_scenario's summary}], writing
/// each ghost's files to `out_dir`/ghost-<k + 1> when `out_dir` is given (its samples.csv with
/// robot k + 1, the id the ghost has in a live session started with `s`). A ghost's fault ends its
/// own run only.
nlohmann::json run_ghosts(const Scenario& s, const std::optional<std::filesystem::path>& out_dir);

}  // namespace psplab
