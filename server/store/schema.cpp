#include "server/store/schema.hpp"

#include <set>
#include <string>

namespace psplab::store {

const std::vector<std::string_view>& migrations() {
  static const std::vector<std::string_view> all = {
      R"(CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
         CREATE TABLE sessions (
           id TEXT PRIMARY KEY,
           serial INTEGER NOT NULL,
           name TEXT NOT NULL,
           token_hash TEXT NOT NULL,
           step INTEGER NOT NULL,
           time REAL NOT NULL,
           checkpoint TEXT NOT NULL,
           export TEXT NOT NULL,
           saved_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));)",
      R"(CREATE TABLE challenges (
           id INTEGER PRIMARY KEY,
           state TEXT NOT NULL,
           scenario TEXT NOT NULL,
           results TEXT NOT NULL,
           saved_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));)",
      R"(CREATE TABLE library_runs (
           id INTEGER PRIMARY KEY AUTOINCREMENT,
           name TEXT NOT NULL UNIQUE,
           source TEXT NOT NULL,
           scenario TEXT NOT NULL,
           summary TEXT NOT NULL,
           created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));
         CREATE TABLE library_rules (
           id INTEGER PRIMARY KEY AUTOINCREMENT,
           name TEXT NOT NULL UNIQUE,
           source TEXT NOT NULL,
           rules TEXT NOT NULL,
           run_id INTEGER,
           created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));
         CREATE TABLE library_sessions (
           id INTEGER PRIMARY KEY AUTOINCREMENT,
           name TEXT NOT NULL UNIQUE,
           source TEXT NOT NULL,
           step INTEGER NOT NULL,
           time REAL NOT NULL,
           checkpoint TEXT NOT NULL,
           export TEXT NOT NULL,
           created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));)",
  };
  return all;
}

int schema_version(SqliteDb& db) { return std::stoi(db.scalar("PRAGMA user_version").value_or("0")); }

void migrate(SqliteDb& db, int target) {
  const int found = schema_version(db);
  if (found > kSchemaVersion)
    throw StoreError(db.file(), "schema version " + std::to_string(found) + " is newer than this psplab's (" +
                                    std::to_string(kSchemaVersion) + "); use a newer psplab or another --data folder");
  for (int k = found + 1; k <= target; ++k) {
    Transaction t(db);
    db.exec(migrations()[static_cast<std::size_t>(k - 1)]);
    db.exec("PRAGMA user_version = " + std::to_string(k));
    t.commit();
  }
}

namespace {

/// The columns of `table` in `db` (none when there is no such table).
std::set<std::string> columns(SqliteDb& db, const std::string& table) {
  std::set<std::string> out;
  Statement s(db, "SELECT name FROM pragma_table_info(?)");
  s.bind(1, table);
  while (s.step()) out.insert(s.text(0));
  return out;
}

}  // namespace

void check_schema(SqliteDb& db) {
  const int version = schema_version(db);
  if (version > kSchemaVersion) return;  // migrate() refuses it, naming both versions
  SqliteDb reference(":memory:");        // what the migrations make at this version
  for (int k = 1; k <= version; ++k) reference.exec(migrations()[static_cast<std::size_t>(k - 1)]);
  std::vector<std::string> tables;
  Statement list(reference, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  while (list.step()) tables.push_back(list.text(0));
  for (const std::string& table : tables) {
    const std::set<std::string> found = columns(db, table);
    if (found.empty())
      throw StoreError(db.file(), "schema version " + std::to_string(version) + " has a table '" + table +
                                      "' that this file lacks: it is no psplab store (move it away or use another "
                                      "--data folder)");
    for (const std::string& column : columns(reference, table))
      if (!found.contains(column))
        throw StoreError(db.file(), "table '" + table + "' lacks its column '" + column + "' (schema version " +
                                        std::to_string(version) + "): it is no psplab store");
  }
}

}  // namespace psplab::store
