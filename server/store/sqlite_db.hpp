#pragma once
// A thin RAII layer over SQLite's C API (Debian's libsqlite3): one open database file and its
// prepared statements. Every failure throws StoreError naming the file and SQLite's message.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace psplab::store {

/// A failure of the store: `file()` is the database file, what() says what went wrong with it;
/// `full()` when it is out of space (the disk or a quota), so that the write could not be kept.
class StoreError : public std::runtime_error {
 public:
  StoreError(const std::filesystem::path& file, const std::string& what, bool full = false)
      : std::runtime_error(file.string() + ": " + what), file_(file), full_(full) {}
  const std::filesystem::path& file() const { return file_; }
  bool full() const { return full_; }

 private:
  std::filesystem::path file_;
  bool full_;
};

class SqliteDb;

/// One prepared statement; bind by 1-based index, step, read columns by 0-based index.
class Statement {
 public:
  Statement(SqliteDb& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind_null(int index);
  /// Runs to the next row: true with a row to read, false when done.
  bool step();
  /// step() of a statement that returns no rows.
  void run();

  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  bool is_null(int column) const;

 private:
  SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// An open database file.
class SqliteDb {
 public:
  /// Opens (creating) `file` for reading and writing. Throws StoreError.
  explicit SqliteDb(const std::filesystem::path& file);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  /// Runs one or more statements that return no rows.
  void exec(std::string_view sql);
  /// The first column of the first row of `sql` as text (none when it returns no row).
  std::optional<std::string> scalar(std::string_view sql);
  /// Rows the last INSERT, UPDATE or DELETE of this connection changed.
  int changes();
  /// Throws StoreError with SQLite's message for result code `rc` (saying "locked" for SQLITE_BUSY,
  /// "not a database" for a corrupt or foreign file) when `rc` is not one of `ok...`.
  void check(int rc, std::string_view doing) const;
  const std::filesystem::path& file() const { return file_; }
  sqlite3* handle() { return db_; }

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
};

/// BEGIN IMMEDIATE … COMMIT, rolled back if not committed.
class Transaction {
 public:
  explicit Transaction(SqliteDb& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

}  // namespace psplab::store
