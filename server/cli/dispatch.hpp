#pragma once
// The `psplab` command line: subcommands print JSON on stdout; bad input gives a one-line
// message on stderr and a non-zero exit (2 = usage/input, 3 = unreachable/fault, 4 = internal).
#include <ostream>
#include <span>
#include <string>

namespace psplab {

/// Runs one command line (without the program name). Returns the process exit code.
int run_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace psplab
