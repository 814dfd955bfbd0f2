#include "server/io/cli_options.hpp"

#include <gtest/gtest.h>

#include "server/io/json_input.hpp"

namespace psplab {
namespace {

TEST(CliOptions, SplitsOptionsAndPositionals) {
  const std::vector<std::string> args{"file.json", "--out", "dir", "extra"};
  const CliOptions o(args, {"out"});
  EXPECT_EQ(o.get("out").value(), "dir");
  EXPECT_EQ(o.positional(), (std::vector<std::string>{"file.json", "extra"}));
  EXPECT_FALSE(o.get("robot").has_value());
  EXPECT_THROW(o.require("robot"), InputError);
}

TEST(CliOptions, RefusesUnknownAndValuelessOptions) {
  const std::vector<std::string> unknown{"--bogus", "1"};
  EXPECT_THROW(CliOptions(unknown, {"out"}), InputError);
  const std::vector<std::string> dangling{"--out"};
  EXPECT_THROW(CliOptions(dangling, {"out"}), InputError);
}

TEST(CliOptions, FlagsTakeNoValue) {
  const std::vector<std::string> args{"--quick", "--out", "dir"};
  const CliOptions o(args, {"out"}, {"quick", "descending"});
  EXPECT_TRUE(o.flag("quick"));
  EXPECT_FALSE(o.flag("descending"));
  EXPECT_EQ(o.get("out").value(), "dir");
  EXPECT_TRUE(o.positional().empty());
}

}  // namespace
}  // namespace psplab
