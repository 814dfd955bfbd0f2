#pragma once
// `psplab report [--out DIR] [--assets DIR] [--jobs N] [--quick]`: runs the experiments and writes
// the Markdown report with its figures (server/report/report.hpp). Exits 4 when a figure or a table is
// missing, so that CI (which runs --quick) fails on it.
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the subcommand; returns the exit code (InputError propagates to run_cli).
int cmd_report(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
