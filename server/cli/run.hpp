#pragma once
// `psplab run SCENARIO.json [--out DIR] [--preset NAME] [--save NAME [--data DIR]]`: one headless
// closed-loop run; prints its summary (and its ghosts' under "ghosts"), writes samples.csv and
// summary.json to DIR (a ghost's to DIR/ghost-K). --save keeps the run (its scenario and score) and
// the rules the main robot learned (a rule set of the same name, linked to the run) in the library
// of the store in --data (default ./psplab-data), replacing earlier entries of that name; a store a
// running server holds is refused naming the file (exit 2). Exits 3 when the run did not complete.
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the subcommand; returns the exit code (InputError propagates to run_cli).
int cmd_run(std::span<const std::string> args, std::ostream& out);

}  // namespace psplab
