#include "server/store/schema.hpp"

#include <gtest/gtest.h>

#include "tests/server/store/store_testing.hpp"

namespace psplab::store {
namespace {

TEST(Schema, EveryVersionMigratesStepByStepToTheCurrentOne) {
  ASSERT_EQ(migrations().size(), static_cast<std::size_t>(kSchemaVersion));
  for (int from = 0; from <= kSchemaVersion; ++from) {
    testing::TempFolder dir;
    SqliteDb db(dir.path() / "x.db");
    migrate(db, from);
    EXPECT_EQ(schema_version(db), from);
    migrate(db);
    EXPECT_EQ(schema_version(db), kSchemaVersion) << "from version " << from;
    // meta, sessions, challenges, the library's three and SQLite's sqlite_sequence (AUTOINCREMENT)
    EXPECT_EQ(db.scalar("SELECT count(*) FROM sqlite_master WHERE type = 'table'"), "7");
    EXPECT_EQ(db.scalar("SELECT count(*) FROM sqlite_master WHERE name LIKE 'library_%'"), "3");
  }
}

TEST(Schema, AFailingMigrationLeavesTheVersionItWasAt) {
  testing::TempFolder dir;
  SqliteDb db(dir.path() / "x.db");
  migrate(db, 1);
  db.exec("CREATE TABLE challenges (x INTEGER)");  // in the way of migration 2
  EXPECT_THROW(migrate(db), StoreError);
  EXPECT_EQ(schema_version(db), 1);
}

TEST(Schema, VersionThreeAddsTheLibraryWithUniqueNamesPerKind) {
  testing::TempFolder dir;
  SqliteDb db(dir.path() / "x.db");
  migrate(db, 2);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM sqlite_master WHERE name LIKE 'library_%'"), "0");
  migrate(db, 3);
  db.exec("INSERT INTO library_runs (name, source, scenario, summary) VALUES ('a', 'upload', '{}', '{}')");
  db.exec("INSERT INTO library_rules (name, source, rules) VALUES ('a', 'upload', '[]')");  // another kind
  EXPECT_THROW(db.exec("INSERT INTO library_runs (name, source, scenario, summary) VALUES ('a', 'x', '{}', '{}')"),
               StoreError);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM library_runs"), "1");
}

}  // namespace
}  // namespace psplab::store
