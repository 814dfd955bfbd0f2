#pragma once
// psplab serve's embedded store: one SQLite file, DIR/psplab.db (`--data DIR`), in WAL mode, held
// by one server at a time, its schema versioned and migrated at open (schema.hpp). It keeps what a
// restart brings back: every live session's last checkpoint and scenario export, the class code,
// the challenges. Nothing here runs on a real-time thread: StoreWriter (store_writer.hpp) does the
// writes of a running server on a thread of its own.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/store/sqlite_db.hpp"

namespace psplab::store {

/// One live session as stored.
struct SessionRecord {
  std::string id;               ///< "main" or a student session's id
  std::int64_t serial = 0;      ///< creation order (the main session: 0)
  std::string name;             ///< the student's name ("teacher" for the main session)
  std::string token_hash;       ///< token_hash() (token_hash.hpp) of the student's token; "" for main (never the token)
  std::int64_t step = 0;        ///< the checkpoint's step
  double time = 0;              ///< its simulated time [s]
  std::string checkpoint;       ///< JSON text: the session's full state at that step
  std::string export_scenario;  ///< JSON text: its scenario export so far
};

/// One challenge as stored.
struct ChallengeRecord {
  std::int64_t id = 0;          ///< 1, 2, … in the order they were started
  std::string state;            ///< "running", "done", …
  std::string scenario;         ///< JSON text: the challenge's scenario
  std::string results;          ///< JSON text: its ranked results
};

class Store {
 public:
  /// The database file's name inside the data folder.
  static constexpr std::string_view kFileName = "psplab.db";

  /// Opens DIR/psplab.db, creating the folder and the file if missing: WAL journal, an exclusive
  /// lock held until the store closes (a second server on the same folder is refused), an integrity
  /// check, then the migrations up to `schema` (kSchemaVersion unless a test builds an older file).
  /// Throws StoreError naming the file: not writable, locked, corrupt or not a database, newer schema.
  explicit Store(const std::filesystem::path& dir, int schema = -1);

  const std::filesystem::path& file() const { return db_.file(); }
  int schema_version();

  std::optional<std::string> meta(std::string_view key);
  void set_meta(std::string_view key, std::string_view value);

  /// Inserts or replaces the session with `record.id`.
  void put_session(const SessionRecord& record);
  void remove_session(std::string_view id);
  /// Every stored session, by serial (the main session first).
  std::vector<SessionRecord> sessions();

  /// Inserts or replaces the challenge with `record.id`.
  void put_challenge(const ChallengeRecord& record);
  /// The challenge with the highest id, if any.
  std::optional<ChallengeRecord> latest_challenge();

 private:
  SqliteDb db_;
};

}  // namespace psplab::store
