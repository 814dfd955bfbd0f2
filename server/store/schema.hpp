#pragma once
// The store's schema, versioned by SQLite's user_version: migration k takes a database at version
// k − 1 to version k, in one transaction; a new file starts at version 0 and takes them all.
//   1  meta (key → value: the class code, …) and sessions (one row per live session: name, token
//      hash, the last checkpoint of its full state, its scenario export so far)
//   2  challenges (each challenge's scenario, state and ranked results)
//   3  the library (library.hpp): library_runs (saved runs: a scenario and its summary),
//      library_rules (saved rule sets, with the run they came from) and library_sessions (saved
//      sessions: a checkpoint and its scenario export), their ids never reused (AUTOINCREMENT)
#include <string_view>
#include <vector>

#include "server/store/sqlite_db.hpp"

namespace psplab::store {

/// The version this build writes.
inline constexpr int kSchemaVersion = 3;

/// The SQL of migration k (k = 1 … kSchemaVersion) at index k − 1.
const std::vector<std::string_view>& migrations();

/// PRAGMA user_version.
int schema_version(SqliteDb& db);

/// Applies the migrations from the database's version up to `target` (kSchemaVersion unless a test
/// builds an older file). Throws StoreError when the file is newer than this build.
void migrate(SqliteDb& db, int target = kSchemaVersion);
/// Checks that `db` holds every table and column its version's migrations make (a file whose
/// user_version says 3 but that lacks a table is no psplab store). Throws StoreError naming the
/// file, the table and the column.
void check_schema(SqliteDb& db);

}  // namespace psplab::store
