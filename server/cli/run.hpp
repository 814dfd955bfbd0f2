#pragma once
// `psplab run SCENARIO.json [--out DIR] [--preset NAME]`: one headless closed-loop run; prints its
// summary (and its ghosts' under "ghosts"), writes samples.csv and summary.json to DIR (a ghost's
// to DIR/ghost-K). Exits 3 when the run did not complete (a fault).
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the subcommand; returns the exit code (InputError propagates to run_cli).
int cmd_run(std::span<const std::string> args, std::ostream& out);

}  // namespace psplab
