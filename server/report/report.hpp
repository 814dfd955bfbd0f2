#pragma once
// `psplab report`: runs the experiments and writes a Markdown report with gnuplot figures into one
// folder (default docs/results): report.md (every number in it is deterministic — a rerun of the
// same build gives the same bytes), machine.md (the wall-clock numbers: control compute time,
// sweep throughput; they change from run to run and machine to machine), figures/*.svg with the
// gnuplot scripts that made them, data/*.dat (what the figures plot) and data/sweeps/*.jsonl (the
// sweep rows). The experiments: the paper's Figs. 3–8 regenerated, the controller comparison,
// robustness maps from the shipped sweeps, the computation claim and the MuJoCo cross-check.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace psplab {

/// What to run and where to write.
struct ReportOptions {
  std::filesystem::path out = "docs/results";
  std::filesystem::path assets = "assets";  ///< scenarios/ and sweeps/ are read from here
  bool quick = false;                       ///< the shortened configuration CI runs
  int jobs = 1;                             ///< threads for the sweeps
  std::string command;                      ///< the command line, written into the report
};

/// What the report holds, and what it should have held but does not.
struct ReportOutcome {
  std::vector<std::string> figures;  ///< SVG paths relative to the output folder
  std::vector<std::string> tables;   ///< table titles
  std::vector<std::string> missing;  ///< figures or tables that are absent or empty
};

/// Runs everything and writes the files; progress goes to `log`. Throws InputError when a shipped
/// scenario or sweep cannot be read, std::runtime_error when gnuplot or MuJoCo fails.
ReportOutcome write_report(const ReportOptions& options, std::ostream& log);

}  // namespace psplab
