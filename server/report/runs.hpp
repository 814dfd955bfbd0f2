#pragma once
// The runs behind `psplab report`: scenarios recorded with their traces for the figures, the
// quick configuration (shortened scenarios and sweeps for CI), and the replay timing of a run's
// final controllers (the only wall-clock numbers; they go to the machine-dependent file).
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/io/scenario.hpp"

namespace psplab {

/// Simulated duration [s] of every scenario in the quick configuration.
inline constexpr double kQuickDuration = 5.0;

/// A scenario JSON cut at `cap` seconds: the duration capped, windows clipped to it (dropped when
/// they start at or after it), timeline entries after it dropped.
nlohmann::json shorten_scenario(nlohmann::json scenario, double cap);
/// A sweep JSON for the quick configuration: the base (or base_file, read from `dir`) shortened,
/// each list of values cut to its first, middle and last, each grid range to 3 steps, samples to 8.
nlohmann::json quicken_sweep(nlohmann::json sweep, const std::filesystem::path& dir, double cap);

/// One recorded instant of a run.
struct TracePoint {
  double time = 0;                                 ///< [s]
  Vec3 tool_desired, tool;                         ///< [m], {B}
  double tool_error = 0;                           ///< [m]
  Vec3 angle_desired, angle, angle_error, torque;  ///< [rad], [rad], [rad], [N·m]
  std::array<int, 3> rules{};
};

/// A run with what the report needs from it.
struct RecordedRun {
  nlohmann::json summary;         ///< run_scenario's summary
  std::vector<TracePoint> trace;  ///< every `decimation`-th step
  std::vector<TracePoint> zoom;   ///< every step with time ≤ zoom_until
  double mean_rules = 0;          ///< rules of all joints, averaged over the steps run
  std::array<std::unique_ptr<JointController>, 3> final_controllers;  ///< at the end of the run
  std::vector<std::pair<Vec3, Vec3>> last_errors;                     ///< (e, ė) of the last ≤ 1000 steps, to replay
};

/// Runs `scenario`, recording every `decimation`-th step and every step up to `zoom_until` [s].
RecordedRun record_run(const Scenario& scenario, int decimation, double zoom_until);

/// Wall-clock cost of one control step (three joints) of a run's final controllers, replaying its
/// last errors: the median over repetitions of the mean, and the largest single step.
struct ControlTiming {
  double mean_ns = 0;
  double max_ns = 0;
};
ControlTiming time_final_controllers(const RecordedRun& run, int repetitions);

}  // namespace psplab
