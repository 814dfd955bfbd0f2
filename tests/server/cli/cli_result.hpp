#pragma once
// Test helper: runs one `psplab` command line in-process and keeps its exit code and output.
#include <sstream>
#include <string>
#include <vector>

#include "server/cli/dispatch.hpp"

namespace psplab {

/// What run_cli returned and printed.
struct CliResult {
  int code;
  std::string out, err;
};

inline CliResult cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace psplab
