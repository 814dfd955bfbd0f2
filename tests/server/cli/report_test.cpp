#include "server/cli/report.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "server/cli/dispatch.hpp"

namespace psplab {
namespace {

TEST(CliReport, BadOptionsAndMissingAssetsAreInputErrors) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"report", "extra"}, "extra: report takes no positional arguments"},
           {{"report", "--jobs", "0"}, "--jobs: must be a whole number"},
           {{"report", "--bogus", "1"}, "--bogus: unknown option"},
           {{"report", "--quick", "--assets", "/nonexistent", "--out", "/tmp/psplab-cli-report"},
            "--assets: cannot open"},
       }) {
    std::ostringstream out, err;
    EXPECT_EQ(run_cli(args, out, err), 2) << err.str();
    EXPECT_NE(err.str().find(message), std::string::npos) << err.str();
  }
}

}  // namespace
}  // namespace psplab
