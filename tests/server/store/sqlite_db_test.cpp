#include "server/store/sqlite_db.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/server/store/store_testing.hpp"

namespace psplab::store {
namespace {

TEST(SqliteDb, BindsStepsAndReadsEveryColumnType) {
  testing::TempFolder dir;
  SqliteDb db(dir.path() / "x.db");
  db.exec("CREATE TABLE t (i INTEGER, r REAL, s TEXT, n TEXT)");
  Statement(db, "INSERT INTO t VALUES (?, ?, ?, ?)")
      .bind(1, std::int64_t{1} << 40)
      .bind(2, 0.1)
      .bind(3, "ä\"b")
      .bind_null(4)
      .run();
  Statement s(db, "SELECT i, r, s, n FROM t");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.integer(0), std::int64_t{1} << 40);
  EXPECT_EQ(s.real(1), 0.1);
  EXPECT_EQ(s.text(2), "ä\"b");
  EXPECT_TRUE(s.is_null(3));
  EXPECT_FALSE(s.step());
}

TEST(SqliteDb, AWriteThatFindsNoRoomIsAFullStoreError) {
  testing::TempFolder dir;
  SqliteDb db(dir.path() / "x.db");
  db.exec("CREATE TABLE t (s TEXT)");
  // SQLite's page limit stands in for the disk here (SQLITE_FULL); tests/api/full_disk.test.js fills a real one
  db.exec("PRAGMA max_page_count = " + db.scalar("PRAGMA page_count").value_or("2"));
  try {
    Statement(db, "INSERT INTO t VALUES (?)").bind(1, std::string(1 << 20, 'x')).run();
    FAIL() << "the write went through";
  } catch (const StoreError& e) {
    EXPECT_TRUE(e.full()) << e.what();
    EXPECT_EQ(e.file(), dir.path() / "x.db");
  }
  try {
    db.exec("SELECT * FROM no_such_table");
    FAIL() << "the query went through";
  } catch (const StoreError& e) {
    EXPECT_FALSE(e.full()) << e.what();
  }
}

TEST(SqliteDb, ATransactionNotCommittedIsRolledBack) {
  testing::TempFolder dir;
  SqliteDb db(dir.path() / "x.db");
  db.exec("CREATE TABLE t (i INTEGER)");
  {
    Transaction t(db);
    db.exec("INSERT INTO t VALUES (1)");
  }
  EXPECT_EQ(db.scalar("SELECT count(*) FROM t"), "0");
  Transaction t(db);
  db.exec("INSERT INTO t VALUES (1)");
  t.commit();
  EXPECT_EQ(db.scalar("SELECT count(*) FROM t"), "1");
}

TEST(SqliteDb, ErrorsNameTheFileAndWhatWentWrong) {
  testing::TempFolder dir;
  const auto file = dir.path() / "junk.db";
  std::ofstream(file) << std::string(4096, 'j');
  SqliteDb db(file);
  try {
    db.exec("SELECT * FROM sqlite_master");
    FAIL() << "a file of junk read as a database";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(std::string(e.what()).find("not a psplab database or is corrupt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SqliteDb(dir.path() / "no" / "such" / "folder.db"), StoreError);
}

}  // namespace
}  // namespace psplab::store
