#pragma once
// Sweep files (`psplab sweep`): a base scenario and the scenario fields to vary, as a full grid or
// a seeded random sample. Runs are numbered 0…run_count()−1 in a fixed order (grid: the first
// parameter varies slowest; random: run k draws from its own counter-based stream), so any shard
// of a sweep can be run anywhere and the rows merged back in run order.
//
//   {
//     "name": "circle-start",                      optional
//     "base": { …a scenario… } | "base_file": "../scenarios/circle-dgfnc.json",
//     "mode": "grid" | "random",                   default grid
//     "samples": 200, "seed": 7,                   random mode only (seed default 1)
//     "parameters": [
//       { "path": "/trajectory/radius", "values": [0.02, 0.03] },
//       { "name": "period", "path": "/trajectory/period", "range": { "from": 3, "to": 5, "steps": 5 } },
//       { "name": "friction", "values": [0.5, 1, 3],
//         "set": [ { "path": "/robot/viscous_friction", "scale": 1e-4 },
//                  { "path": "/robot/coulomb_friction", "scale": 0.005 } ] },
//       { "name": "sequence", "generate": "interactions", "intensity": 1,
//         "range": { "from": 0, "to": 199, "steps": 200 } }
//     ],
//     "pass": { "metric": "steady.rms_mm", "max": 0.010 }   optional: a pass/fail column
//   }
//
// A path is a JSON pointer (RFC 6901) into the scenario; missing objects on the way are created.
// With "set", the value is written to every target, multiplied by the target's scale (numbers
// only). With "generate": "interactions" (grid mode), each value is the seed of a random interaction
// sequence (server/batch/interaction.hpp) written into the scenario after the other parameters: its timeline,
// duration and window "end"; the row lists the sequence's kinds. "intensity" (0.1–4, default 1) scales
// its pushes, payloads and torque steps; "gains_from" (a controller object) is the controller whose
// values its gain changes scale, instead of the scenario's. Ranges: grid takes `steps` evenly spaced values from..to
// (geometric with "log": true); random draws uniformly (log-uniformly) in [from, to].
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace psplab {

/// Where a parameter's value is written in the scenario.
struct SweepTarget {
  nlohmann::json::json_pointer path;  ///< into the scenario JSON
  std::optional<double> scale;        ///< written value = value × scale (numeric values only)
};

/// A continuous range of one parameter.
struct SweepRange {
  double from = 0;
  double to = 0;
  int steps = 0;     ///< grid mode: number of values, ≥ 1 (1 gives `from`); 0 in random mode
  bool log = false;  ///< geometric spacing / log-uniform draws (from, to > 0)
};

/// One varied parameter: its name in the rows, its targets and its values.
struct SweepParameter {
  std::string name;                  ///< row key; the path when not given
  std::vector<SweepTarget> targets;  ///< one or more, or none when `generate`
  bool generate = false;             ///< each value seeds an interaction sequence (server/batch/interaction.hpp)
  double intensity = 1;              ///< of the generated sequences
  nlohmann::json gains_from;  ///< the controller whose gains the sequences' gain changes scale (null: the scenario's)
  std::vector<nlohmann::json> values;  ///< explicit values, or empty when `range` is given
  std::optional<SweepRange> range;
};

enum class SweepMode { grid, random };

/// Optional pass/fail criterion added to each row: completed without fault and metric ≤ max.
struct SweepPass {
  std::string metric;  ///< a row metric name (see sweep_metric_names)
  double max = 0;
};

/// A parsed, validated sweep.
struct Sweep {
  std::string name;
  nlohmann::json base;             ///< the base scenario, as JSON
  std::filesystem::path base_dir;  ///< resolves relative files in the scenario
  SweepMode mode = SweepMode::grid;
  std::uint64_t seed = 1;  ///< random mode
  long samples = 0;        ///< random mode: number of runs
  std::vector<SweepParameter> parameters;
  std::optional<SweepPass> pass;

  /// Number of runs: the grid's size or `samples`.
  long run_count() const;
  /// The parameter values of run k, {name: value}.
  nlohmann::json run_parameters(long run) const;
  /// The scenario JSON of run k: the base with the values written, generated sequences last. Throws
  /// InputError naming the parameter when a path cannot be written. Appends the kinds of the generated
  /// changes to `sequence` when given.
  nlohmann::json run_scenario(long run, std::vector<std::string>* sequence = nullptr) const;
  /// A fingerprint of the sweep's definition (FNV-1a of its canonical JSON), shared by its shards.
  std::string fingerprint() const;
};

/// Limits of a sweep file.
inline constexpr std::size_t kMaxSweepParameters = 32;
inline constexpr std::size_t kMaxSweepValues = 10000;  ///< per parameter (values or steps)
inline constexpr long kMaxSweepRuns = 10'000'000;      ///< grid size or samples
inline constexpr std::size_t kMaxSweepTargets = 16;    ///< per parameter

/// Parses a sweep; `dir` resolves "base_file" and files inside the scenario. Throws InputError
/// naming the field and the limit. Checks the base scenario, and each parameter value (each grid
/// value, each listed value, both ends of a random range) written alone into it: a typo fails here,
/// before any run. A combination that is invalid only together (a radius too large at that centre)
/// is not an input error: its row reports the error.
Sweep parse_sweep(const nlohmann::json& j, const std::filesystem::path& dir);
/// Reads and parses a sweep file.
Sweep load_sweep(const std::filesystem::path& file);

/// The metric names a row of a scenario with these analysis window names carries.
std::vector<std::string> sweep_metric_names(const std::vector<std::string>& windows);

}  // namespace psplab
