#include "server/store/library.hpp"

#include <gtest/gtest.h>

#include "server/store/schema.hpp"
#include "server/store/store.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab::store {
namespace {

SavedRun run(std::string name) {
  return {std::move(name), "psplab run circle.json", R"({"name": "circle", "duration": 2})", R"({"itae": 1.5})"};
}

TEST(Library, KindsAndTheirNames) {
  for (LibraryKind k : {LibraryKind::run, LibraryKind::rules, LibraryKind::session})
    EXPECT_EQ(library_kind(library_kind_name(k)), k);
  EXPECT_EQ(library_kind_name(LibraryKind::run), "runs");
  EXPECT_EQ(library_kind_name(LibraryKind::session), "sessions");
  EXPECT_FALSE(library_kind("run"));
  EXPECT_FALSE(library_kind(""));
}

TEST(Library, EntriesSurviveAReopenWithTheirJsonSizeAndTime) {
  testing::TempFolder dir;
  std::int64_t run_id = 0, rules_id = 0, session_id = 0;
  {
    Store s(dir.path());
    run_id = s.add_run(run("first"));
    EXPECT_EQ(s.add_run(run("second")), run_id + 1);
    rules_id = s.add_rules({"learned", "session main at step 10", "[{}, {}, {}]", run_id});
    session_id = s.add_saved_session(
        {"class at 5 s", "session main at step 5000", 5000, 5.0, R"({"step": 5000})", R"({"name": "x"})"});
  }
  Store s(dir.path());
  const auto runs = s.library(LibraryKind::run);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].name, "first");
  EXPECT_EQ(runs[1].name, "second");
  EXPECT_EQ(runs[0].source, "psplab run circle.json");
  EXPECT_EQ(runs[0].size, static_cast<std::int64_t>(run("first").scenario.size() + run("first").summary.size()));
  EXPECT_EQ(runs[0].created.size(), 24u) << runs[0].created;  // 2026-12-18T02:07:22.123Z
  EXPECT_EQ(runs[0].created.back(), 'Z');
  EXPECT_FALSE(runs[0].run_id);
  const auto got = s.run(run_id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->scenario, run("first").scenario);
  EXPECT_EQ(got->summary, run("first").summary);

  const auto rules = s.rules(rules_id);
  ASSERT_TRUE(rules);
  EXPECT_EQ(rules->rules, "[{}, {}, {}]");
  EXPECT_EQ(rules->run_id, run_id);
  EXPECT_EQ(s.library_item(LibraryKind::rules, rules_id)->run_id, run_id);

  const auto session = s.saved_session(session_id);
  ASSERT_TRUE(session);
  EXPECT_EQ(session->step, 5000);
  EXPECT_EQ(session->time, 5.0);
  EXPECT_EQ(session->checkpoint, R"({"step": 5000})");
  EXPECT_EQ(session->export_scenario, R"({"name": "x"})");
  EXPECT_FALSE(s.saved_session(session_id + 1));
  EXPECT_FALSE(s.library_item(LibraryKind::session, session_id + 1));
}

TEST(Library, NamesAreUniquePerKindAndRenameKeepsThemSo) {
  testing::TempFolder dir;
  Store s(dir.path());
  const std::int64_t a = s.add_run(run("a"));
  const std::int64_t b = s.add_run(run("b"));
  s.add_rules({"a", "upload", "[]", std::nullopt});  // the same name in another kind is fine
  EXPECT_THROW(s.add_run(run("a")), StoreError);
  EXPECT_EQ(s.library_find(LibraryKind::run, "a"), a);
  EXPECT_FALSE(s.library_find(LibraryKind::run, "c"));
  EXPECT_THROW(s.rename_library_item(LibraryKind::run, b, "a"), StoreError);
  EXPECT_TRUE(s.rename_library_item(LibraryKind::run, b, "c"));
  EXPECT_EQ(s.library_find(LibraryKind::run, "c"), b);
  EXPECT_FALSE(s.rename_library_item(LibraryKind::run, 999, "d"));
  EXPECT_EQ(s.library(LibraryKind::run).size(), 2u);
}

TEST(Library, RemovingARunKeepsItsRuleSetsWithoutTheirRun) {
  testing::TempFolder dir;
  Store s(dir.path());
  const std::int64_t r = s.add_run(run("a"));
  const std::int64_t rules = s.add_rules({"a rules", "psplab run", "[]", r});
  EXPECT_TRUE(s.remove_library_item(LibraryKind::run, r));
  EXPECT_FALSE(s.remove_library_item(LibraryKind::run, r));
  EXPECT_TRUE(s.library(LibraryKind::run).empty());
  ASSERT_TRUE(s.rules(rules));
  EXPECT_FALSE(s.rules(rules)->run_id);
  EXPECT_TRUE(s.remove_library_item(LibraryKind::rules, rules));
  EXPECT_TRUE(s.library(LibraryKind::rules).empty());
}

TEST(Library, PsplabRunSaveReplacesTheEntriesOfTheSameNames) {
  testing::TempFolder dir;
  Store s(dir.path());
  const auto [run1, rules1] = s.put_run_with_rules(run("circle"), {"circle", "psplab run", "[1]", std::nullopt});
  SavedRun again = run("circle");
  again.summary = R"({"itae": 0.5})";
  const auto [run2, rules2] = s.put_run_with_rules(again, {"circle", "psplab run", "[2]", std::nullopt});
  EXPECT_NE(run1, run2);
  EXPECT_NE(rules1, rules2);
  ASSERT_EQ(s.library(LibraryKind::run).size(), 1u);
  ASSERT_EQ(s.library(LibraryKind::rules).size(), 1u);
  EXPECT_EQ(s.run(run2)->summary, R"({"itae": 0.5})");
  EXPECT_EQ(s.rules(rules2)->rules, "[2]");
  EXPECT_EQ(s.rules(rules2)->run_id, run2);
}

TEST(Library, AVersionTwoFileMigratesKeepingItsClassAndGetsAnEmptyLibrary) {
  testing::TempFolder dir;
  {
    Store old(dir.path(), 2);
    old.set_meta("class", R"({"class_code": "ABC123"})");
    old.put_challenge({1, "done", "{}", "[]"});
    EXPECT_THROW(old.library(LibraryKind::run), StoreError) << "version 2 has no library";
  }
  Store s(dir.path());
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  EXPECT_EQ(s.meta("class"), R"({"class_code": "ABC123"})");
  EXPECT_TRUE(s.latest_challenge());
  for (LibraryKind k : {LibraryKind::run, LibraryKind::rules, LibraryKind::session}) EXPECT_TRUE(s.library(k).empty());
  EXPECT_EQ(s.add_run(run("new")), 1);
}

}  // namespace
}  // namespace psplab::store
