#pragma once
// Running a sweep (server/batch/sweep_file): one JSON row per run, on a pool of threads, written in run
// order so that the output does not depend on the number of threads. A row holds no wall-clock
// number, so it is the same on every machine and every rerun:
//   {"run": k, "params": {name: value…}, "metrics": {…}}   or, for an invalid combination,
//   {"run": k, "params": {…}, "error": "trajectory: leaves the workspace …"}
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "server/batch/sweep_file.hpp"

namespace psplab {

/// The runs one process does: run k belongs to shard k mod count.
struct SweepShard {
  long index = 0;  ///< in [0, count)
  long count = 1;  ///< ≥ 1
};

/// Number of runs of a sweep with `total` runs that fall into `shard`.
long shard_size(long total, const SweepShard& shard);

/// The file stem of a shard's output: "runs" for an unsharded sweep, else "runs-I-of-N". Rows go to
/// STEM.jsonl, the shard's description (sweep, counts, throughput) to STEM.json.
std::string shard_stem(const SweepShard& shard);

/// The flat metrics of a `run_scenario` summary (names: sweep_metric_names), with "pass" when a
/// criterion is given.
nlohmann::json sweep_metrics(const nlohmann::json& summary, const std::optional<SweepPass>& pass);

/// One run's row and the simulated time it covered.
struct SweepRow {
  nlohmann::json row;
  double simulated = 0;  ///< [s] of simulated time, warm-start learning included
};

/// Runs run k of the sweep.
SweepRow run_sweep_row(const Sweep& sweep, long run);

/// Progress of a sweep, as reported while it runs.
struct SweepProgress {
  long done = 0;         ///< rows written
  long total = 0;        ///< rows of the shard
  double elapsed = 0;    ///< wall-clock since the start [s]
  double simulated = 0;  ///< simulated time of the rows written [s]
};

/// Runs the shard's runs on `jobs` threads (≥ 1). `write` receives each row in run order, on the
/// calling thread; `progress` is called on the calling thread
/// about every `interval` seconds and once at the end. Returns the final progress. An exception
/// other than a row's own input error stops the pool and is rethrown.
SweepProgress run_sweep(const Sweep& sweep, const SweepShard& shard, int jobs,
                        const std::function<void(const nlohmann::json&)>& write,
                        const std::function<void(const SweepProgress&)>& progress, double interval = 1.0);

}  // namespace psplab
