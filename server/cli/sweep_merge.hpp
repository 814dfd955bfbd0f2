#pragma once
// `psplab sweep-merge DIR… [--out FILE] [--rank METRIC [--descending] [--top N]]`: joins the
// shards of one sweep (the runs*.json descriptions and their rows in the given folders), checks
// that every shard and every run is there exactly once and that all belong to the same sweep, and
// writes the rows in run order (byte for byte as the shards wrote them) to FILE or stdout. With
// --rank, stdout gets the completed runs ranked by the metric instead (smallest first), each row
// with its "rank"; runs that faulted, failed or lack the metric follow, unranked.
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the subcommand; returns the exit code (InputError propagates to run_cli).
int cmd_sweep_merge(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
