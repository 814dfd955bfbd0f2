#include "server/store/store.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "server/store/schema.hpp"
#include "tests/server/store/store_testing.hpp"

namespace psplab::store {
namespace {

SessionRecord session(std::string id, std::int64_t serial) {
  return {id,
          serial,
          "name of " + id,
          "hash of " + id,
          1000 * serial,
          static_cast<double>(serial),
          R"({"robots": []})",
          R"({"trajectory": {"kind": "circle"}})"};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST(Store, ANewFolderGetsTheCurrentSchemaInWalMode) {
  testing::TempFolder dir;
  const auto data = dir.path() / "data" / "nested";
  Store s(data);
  EXPECT_EQ(s.file(), data / "psplab.db");
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  s.set_meta("class_code", "ABC123");
  EXPECT_TRUE(std::filesystem::exists(data / "psplab.db-wal")) << "WAL journal";
}

TEST(Store, SessionsMetaAndChallengesSurviveAReopen) {
  testing::TempFolder dir;
  {
    Store s(dir.path());
    s.put_session(session("b", 2));
    s.put_session(session("main", 0));
    s.put_session(session("a", 1));
    SessionRecord changed = session("a", 1);
    changed.step = 77;
    s.put_session(changed);  // replaces
    s.put_session(session("gone", 3));
    s.remove_session("gone");
    s.set_meta("class_code", "ABC123");
    s.put_challenge({1, "done", R"({"duration": 5})", "[]"});
    s.put_challenge({2, "running", R"({"duration": 6})", "[1]"});
  }
  Store s(dir.path());
  const auto all = s.sessions();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].id, "main");
  EXPECT_EQ(all[1].id, "a");
  EXPECT_EQ(all[1].step, 77);
  EXPECT_EQ(all[2].id, "b");
  EXPECT_EQ(all[2].token_hash, "hash of b");
  EXPECT_EQ(all[2].checkpoint, R"({"robots": []})");
  EXPECT_EQ(all[2].export_scenario, R"({"trajectory": {"kind": "circle"}})");
  EXPECT_EQ(s.meta("class_code"), "ABC123");
  EXPECT_FALSE(s.meta("missing"));
  const auto c = s.latest_challenge();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->id, 2);
  EXPECT_EQ(c->state, "running");
  EXPECT_EQ(c->results, "[1]");
}

TEST(Store, MigratesAVersionOneFileKeepingItsSessions) {
  testing::TempFolder dir;
  {
    Store old(dir.path(), 1);
    EXPECT_EQ(old.schema_version(), 1);
    old.put_session(session("main", 0));
    old.set_meta("class_code", "OLD111");
    EXPECT_THROW(old.latest_challenge(), StoreError) << "version 1 has no challenges table";
  }
  Store s(dir.path());
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  ASSERT_EQ(s.sessions().size(), 1u);
  EXPECT_EQ(s.sessions()[0].checkpoint, R"({"robots": []})");
  EXPECT_EQ(s.meta("class_code"), "OLD111");
  s.put_challenge({1, "done", "{}", "[]"});
  EXPECT_TRUE(s.latest_challenge());
}

TEST(Store, ASecondServerOnTheSameFolderIsRefusedNamingTheFile) {
  testing::TempFolder dir;
  Store first(dir.path());
  const std::string e = error_of([&] { Store second(dir.path()); });
  EXPECT_NE(e.find((dir.path() / "psplab.db").string()), std::string::npos) << e;
  EXPECT_NE(e.find("locked by another process"), std::string::npos) << e;
}

TEST(Store, ACorruptFileIsAnErrorNamingItNeverAFreshStart) {
  testing::TempFolder dir;
  const auto file = dir.path() / "psplab.db";
  std::ofstream(file) << std::string(8192, 'x');
  const std::string e = error_of([&] { Store s(dir.path()); });
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a psplab database or is corrupt"), std::string::npos) << e;
  EXPECT_EQ(std::filesystem::file_size(file), 8192u) << "the file is left as it was";
}

TEST(Store, AFileFromANewerPsplabIsRefused) {
  testing::TempFolder dir;
  {
    SqliteDb db(dir.path() / "psplab.db");
    db.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1));
  }
  const std::string e = error_of([&] { Store s(dir.path()); });
  EXPECT_NE(e.find("is newer than this psplab's"), std::string::npos) << e;
}

TEST(Store, ADataPathThatIsAFileIsRefused) {
  testing::TempFolder dir;
  std::ofstream(dir.path() / "plain") << "x";
  EXPECT_NE(error_of([&] { Store s(dir.path() / "plain"); }), "");
}

}  // namespace
}  // namespace psplab::store
