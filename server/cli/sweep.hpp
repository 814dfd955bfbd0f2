#pragma once
// `psplab sweep SWEEP.json --out DIR [--jobs N] [--shard I/N | --shards N]`: runs a sweep (or one
// shard of it) on a thread pool, one JSON row per run into DIR/runs.jsonl (DIR/runs-I-of-N.jsonl
// for a shard) and the shard's description into the matching .json; progress on stderr. Without
// --shard, the index comes from JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) when it is set, and
// the count from --shards or PSPLAB_SHARDS.
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the subcommand; returns the exit code (InputError propagates to run_cli).
int cmd_sweep(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
