#include "server/io/json_input.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>

namespace psplab {
namespace {

using nlohmann::json;

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(JsonInput, NumbersMustBeFiniteAndInRange) {
  EXPECT_EQ(read_number(json(2.5), "x"), 2.5);
  EXPECT_EQ(field_of([] { read_number(json("2"), "a.b"); }), "a.b");
  EXPECT_EQ(field_of([] { read_number(json(5.0), "gain", 0, 1); }), "gain");
  try {
    read_number(json(5.0), "gain", 0, 1);
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "gain: must be in [0, 1], got 5");
  }
}

TEST(JsonInput, VectorsNeedThreeNumbers) {
  EXPECT_EQ(read_vec3(json::array({1, 2, 3}), "v"), Vec3(1, 2, 3));
  EXPECT_EQ(field_of([] { read_vec3(json::array({1, 2}), "v"); }), "v");
  EXPECT_EQ(field_of([] { read_vec3(json::array({1, "x", 3}), "v"); }), "v[1]");
}

TEST(JsonInput, UnknownKeysAreRefusedByName) {
  const json j = {{"a", 1}, {"typo", 2}};
  EXPECT_EQ(field_of([&] { require_keys(j, "root", {"a", "b"}); }), "root.typo");
  EXPECT_EQ(field_of([&] { require_keys(j, "root", {"a", "typo"}); }), "(no error)");
  EXPECT_EQ(field_of([] { require_keys(json::array(), "root", {"a"}); }), "root");
}

TEST(JsonInput, CommandLineVectorsParseStrictly) {
  EXPECT_EQ(parse_vec3_argument("0.25,-1e-3,3", "--d", 10), Vec3(0.25, -1e-3, 3));
  for (const char* bad : {"1,2", "1,2,3,4", "1,,3", "a,b,c", "1,2,inf", "1, 2, 3", "", "1e308,0,0", "0,-11,0"})
    EXPECT_EQ(field_of([&] { parse_vec3_argument(bad, "--d", 10); }), "--d") << bad;
}

TEST(JsonInput, CommandLineIntegersParseStrictly) {
  EXPECT_EQ(parse_integer_argument("12", "--jobs", 1, 64), 12);
  for (const char* bad : {"0", "65", "1.5", "3x", "", "-2", " 4"})
    EXPECT_EQ(field_of([&] { parse_integer_argument(bad, "--jobs", 1, 64); }), "--jobs") << bad;
}

TEST(JsonInput, EnumNamesAreReadAndWrittenFromOneTable) {
  enum class Shade { light, dark };
  constexpr std::array<std::pair<const char*, Shade>, 2> kShades{{{"light", Shade::light}, {"dark", Shade::dark}}};
  EXPECT_EQ(read_enum<Shade>(nlohmann::json(enum_name(Shade::dark, kShades)), "shade", kShades), Shade::dark);
  try {
    read_enum<Shade>(nlohmann::json("grey"), "shade", kShades);
    FAIL() << "an unknown name was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "shade");
    EXPECT_NE(std::string(e.what()).find("light, dark"), std::string::npos) << e.what();
  }
}

TEST(JsonInput, PathsJoin) {
  EXPECT_EQ(join_path("", "a"), "a");
  EXPECT_EQ(join_path("a", "b"), "a.b");
}

}  // namespace
}  // namespace psplab

namespace psplab {
namespace {

TEST(JsonInput, NestingDepthIsCountedOutsideStringsOnly) {
  EXPECT_FALSE(nests_deeper_than(R"({"a": [1, {"b": []}]})", 4));
  EXPECT_TRUE(nests_deeper_than(R"({"a": [1, {"b": []}]})", 3));
  EXPECT_FALSE(nests_deeper_than(R"({"a": "[[[[[[\"[[["})", 1)) << "brackets inside strings, escaped quotes";
  EXPECT_FALSE(nests_deeper_than(std::string(64, '[') + std::string(64, ']'), kMaxJsonDepth));
  EXPECT_TRUE(nests_deeper_than(std::string(100000, '[') + std::string(100000, ']'), kMaxJsonDepth));
}

/// `text` written to a file of its own under the test's temporary folder.
std::filesystem::path file_with(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

TEST(JsonInput, AFileNestedTooDeeplyIsRefusedBeforeParsingNamingTheLimit) {
  const auto deep = file_with("deep.json", std::string(70000, '[') + std::string(70000, ']'));
  try {
    read_json_file(deep, "--scenario");
    FAIL() << "a 70 000-level file was parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--scenario");
    EXPECT_NE(e.reason().find("deeper than 64 levels"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_json_file(file_with("flat.json", R"({"a": [1, 2]})"), "--scenario")["a"][1], 2);
}

TEST(JsonInput, AMissingOrBrokenFileNamesTheFileAndTheOption) {
  try {
    read_json_file("/nonexistent/x.json", "--robot");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--robot: cannot open '/nonexistent/x.json'");
  }
  EXPECT_THROW(read_json_file(file_with("broken.json", "{\"a\": "), "--robot"), InputError);
}

}  // namespace
}  // namespace psplab
