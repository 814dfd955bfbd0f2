#pragma once
// `psplab bench-ws`: the load tool for a running `psplab serve` (docs/load.md).
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs the load tool with the arguments after "bench-ws"; prints its report as JSON on `out`.
/// Returns 0 when the run completed (whatever the figures), throws InputError for bad options.
int cmd_bench_ws(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
