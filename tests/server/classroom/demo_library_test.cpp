#include "server/classroom/demo_library.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "server/io/json_input.hpp"

namespace psplab::classroom {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A fresh folder with `files` (name → text).
fs::path folder(const std::vector<std::pair<std::string, std::string>>& files) {
  const fs::path dir =
      fs::temp_directory_path() / ("psplab-demos-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                   "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, text] : files) std::ofstream(dir / name) << text;
  return dir;
}

TEST(DemoLibrary, ListsTheScenariosWithATitleInNameOrder) {
  const fs::path dir = folder({
      {"b-push.json", R"({"name": "b-push", "title": "A push", "description": "It pushes. Then it recovers."})"},
      {"a-start.json", R"({"name": "a-start", "title": "The start", "description": "No rules at first"})"},
      {"plain.json", R"({"name": "plain", "description": "a scenario, not a demo"})"},
      {"notes.txt", "not json"},
  });
  std::vector<std::string> skipped;
  const DemoLibrary demos(
      dir, [](const json&) {},
      [&](const fs::path& f, const std::string&) { skipped.push_back(f.filename().string()); });
  ASSERT_EQ(demos.demos().size(), 2u);
  EXPECT_EQ(demos.demos()[0].name, "a-start");
  EXPECT_EQ(demos.demos()[1].title, "A push");
  EXPECT_EQ(demos.demos()[1].summary, "It pushes.");
  EXPECT_EQ(demos.demos()[1].description, "It pushes. Then it recovers.");
  EXPECT_EQ(demos.demos()[0].summary, "No rules at first");
  EXPECT_TRUE(skipped.empty());
  ASSERT_NE(demos.find("b-push"), nullptr);
  EXPECT_EQ(demos.find("b-push")->scenario["name"], "b-push");
  EXPECT_EQ(demos.find("plain"), nullptr);
  EXPECT_EQ(demos.list_json()["demos"][0], json::parse(R"({"name": "a-start", "title": "The start",
      "summary": "No rules at first", "description": "No rules at first"})"));
  fs::remove_all(dir);
}

TEST(DemoLibrary, LeavesOutWhatCannotRunAndSaysWhy) {
  const fs::path dir = folder({
      {"broken.json", "{\"title\": "},
      {"refused.json", R"({"title": "Too heavy", "robot": {"payload_mass": 9}})"},
      {"untitled.json", R"({"title": 3})"},
      {"good.json", R"({"title": "Fine"})"},
  });
  std::map<std::string, std::string> skipped;
  const DemoLibrary demos(
      dir,
      [](const json& j) {
        if (j.contains("robot")) throw InputError("robot.payload_mass", "not this session's robot");
      },
      [&](const fs::path& f, const std::string& why) { skipped[f.filename().string()] = why; });
  ASSERT_EQ(demos.demos().size(), 1u);
  EXPECT_EQ(demos.demos()[0].name, "good");
  ASSERT_EQ(skipped.size(), 3u);
  EXPECT_NE(skipped["broken.json"].find("is not valid JSON"), std::string::npos) << skipped["broken.json"];
  EXPECT_EQ(skipped["refused.json"], "robot.payload_mass: not this session's robot");
  EXPECT_NE(skipped["untitled.json"].find("title"), std::string::npos);
  fs::remove_all(dir);
}

TEST(DemoLibrary, AMissingFolderHasNoDemos) {
  const DemoLibrary demos(
      "/nonexistent/psplab-demos", [](const json&) {}, [](const fs::path&, const std::string&) {});
  EXPECT_TRUE(demos.demos().empty());
  EXPECT_EQ(DemoLibrary().list_json(), json::parse(R"({"demos": []})"));
}

TEST(DemoLibrary, TheDefaultFolderIsTheRepositorysScenarios) {
  const fs::path source = PSPLAB_SOURCE_DIR;
  EXPECT_EQ(default_demos_dir(source / "build" / "release" / "server" / "psplab", "/elsewhere"),
            source / "assets" / "scenarios");
  EXPECT_EQ(default_demos_dir("/usr/bin/psplab", source), source / "assets" / "scenarios");
}

}  // namespace
}  // namespace psplab::classroom
