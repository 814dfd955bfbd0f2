#include "server/cli/sweep.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "server/batch/sweep_run.hpp"
#include "server/io/cli_options.hpp"
#include "server/io/json_input.hpp"

namespace psplab {
namespace {

using nlohmann::json;

constexpr long kMaxShards = 100000;
constexpr long kMaxJobs = 1024;

/// "I/N" → shard.
SweepShard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw InputError("--shard", "expects I/N (e.g. 0/4), got '" + text + "'");
  SweepShard s;
  s.count = parse_integer_argument(text.substr(slash + 1), "--shard", 1, kMaxShards);
  s.index = parse_integer_argument(text.substr(0, slash), "--shard", 0, s.count - 1);
  return s;
}

/// --shard, else JOB_COMPLETION_INDEX with --shards or PSPLAB_SHARDS, else the whole sweep.
SweepShard shard_option(const CliOptions& opts) {
  const auto shard = opts.get("shard");
  const auto shards = opts.get("shards");
  if (shard) {
    if (shards)
      throw InputError("--shards", "give either --shard I/N or --shards N (with JOB_COMPLETION_INDEX), not both");
    return parse_shard(*shard);
  }
  const char* index = std::getenv("JOB_COMPLETION_INDEX");
  const char* count_env = std::getenv("PSPLAB_SHARDS");
  if (!index) {
    if (shards) throw InputError("--shards", "needs JOB_COMPLETION_INDEX in the environment (or use --shard I/N)");
    return {};
  }
  if (!shards && !count_env)
    throw InputError("JOB_COMPLETION_INDEX",
                     "is set, but the shard count is not: give --shards N or set PSPLAB_SHARDS");
  SweepShard s;
  s.count = shards ? parse_integer_argument(*shards, "--shards", 1, kMaxShards)
                   : parse_integer_argument(count_env, "PSPLAB_SHARDS", 1, kMaxShards);
  s.index = parse_integer_argument(index, "JOB_COMPLETION_INDEX", 0, s.count - 1);
  return s;
}

std::string format_duration(double seconds) {
  std::ostringstream os;
  if (seconds >= 3600)
    os << std::fixed << std::setprecision(1) << seconds / 3600 << " h";
  else if (seconds >= 60)
    os << std::fixed << std::setprecision(1) << seconds / 60 << " min";
  else
    os << std::fixed << std::setprecision(0) << seconds << " s";
  return os.str();
}

void report_progress(std::ostream& err, const SweepProgress& p) {
  const double rate = p.elapsed > 0 ? static_cast<double>(p.done) / p.elapsed : 0;
  err << "sweep: " << p.done << "/" << p.total << " runs, " << std::fixed << std::setprecision(2) << rate << " runs/s, "
      << std::setprecision(1) << (p.elapsed > 0 ? p.simulated / p.elapsed : 0) << " simulated s/s";
  if (p.done < p.total && rate > 0)
    err << ", ETA " << format_duration(static_cast<double>(p.total - p.done) / rate);
  else if (p.done == p.total)
    err << ", done in " << format_duration(p.elapsed);
  err << std::defaultfloat << "\n";
}

}  // namespace

int cmd_sweep(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const CliOptions opts(args, {"out", "jobs", "shard", "shards", "scenario"});
  if (opts.positional().size() != 1) throw InputError("SWEEP.json", "sweep takes exactly one sweep file");
  const Sweep sweep = load_sweep(opts.positional()[0]);
  if (const auto run = opts.get("scenario")) {  // one run's scenario, to rerun it alone with `psplab run`
    out << sweep.run_scenario(parse_integer_argument(*run, "--scenario", 0, sweep.run_count() - 1)).dump(2) << "\n";
    return 0;
  }
  const std::filesystem::path dir = opts.require("out");
  const SweepShard shard = shard_option(opts);
  const long hardware = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  const int jobs = static_cast<int>(opts.integer("jobs", hardware, 1, kMaxJobs));

  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError("--out", "cannot create '" + dir.string() + "': " + error.message());
  const std::string stem = shard_stem(shard);
  const std::filesystem::path rows_file = dir / (stem + ".jsonl"), partial = dir / (stem + ".jsonl.partial");
  std::ofstream rows(partial);
  if (!rows) throw InputError("--out", "cannot write '" + partial.string() + "'");

  long errors = 0, passed = 0;
  const SweepProgress p = run_sweep(
      sweep, shard, jobs,
      [&](const json& row) {
        rows << row.dump() << '\n';
        errors += row.contains("error");
        passed += row.contains("metrics") && row["metrics"].value("pass", false);
      },
      [&](const SweepProgress& progress) { report_progress(err, progress); });
  rows.close();
  if (!rows) throw InputError("--out", "cannot write '" + partial.string() + "'");
  std::filesystem::rename(partial, rows_file);

  json info = {{"sweep", sweep.name},
               {"fingerprint", sweep.fingerprint()},
               {"runs_total", sweep.run_count()},
               {"shard", shard.index},
               {"shards", shard.count},
               {"runs", p.done},
               {"errors", errors},
               {"rows", rows_file.filename().string()},
               {"jobs", jobs},
               {"wall_s", p.elapsed},
               {"runs_per_s", p.elapsed > 0 ? static_cast<double>(p.done) / p.elapsed : 0.0},
               {"simulated_s", p.simulated},
               {"simulated_s_per_wall_s", p.elapsed > 0 ? p.simulated / p.elapsed : 0.0}};
  if (sweep.pass) info["passed"] = passed;
  std::ofstream(dir / (stem + ".json")) << info.dump(2) << "\n";
  out << info.dump(2) << "\n";
  return 0;
}

}  // namespace psplab
