#pragma once
// psplab serve's embedded store: one SQLite file, DIR/psplab.db (`--data DIR`), in WAL mode, held
// by one server at a time, its schema versioned and migrated at open (schema.hpp). It keeps what a
// restart brings back: every live session's last checkpoint and scenario export, the class code,
// the challenges; and the library (library.hpp): saved runs, rule sets and sessions. Nothing here
// runs on a real-time thread: StoreWriter (store_writer.hpp) does the writes of a running server on
// a thread of its own.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/store/library.hpp"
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
  std::int64_t id = 0;   ///< 1, 2, … in the order they were started
  std::string state;     ///< "running", "done", …
  std::string scenario;  ///< JSON text: the challenge's scenario
  std::string results;   ///< JSON text: its ranked results
};

class Store {
 public:
  /// The database file's name inside the data folder.
  static constexpr std::string_view kFileName = "psplab.db";
  /// Free space a store needs on its filesystem to open [bytes]: a few minutes of a class's
  /// checkpoints (a session's is ~30 KiB), so that a start on a full disk is refused, not a
  /// class that loses its work minutes later.
  static constexpr std::uintmax_t kMinFreeBytes = 4u << 20;

  /// Opens DIR/psplab.db, creating the folder and the file if missing: WAL journal, an exclusive
  /// lock held until the store closes (a second server on the same folder is refused), an integrity
  /// check, then the migrations up to `schema` (kSchemaVersion unless a test builds an older file).
  /// Throws StoreError naming the file: not writable, locked, corrupt or not a database, newer schema,
  /// less than kMinFreeBytes free beside it (full()).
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

  // The library (defined in library.cpp). Ids are per kind; a name is unique within its kind.
  /// Every entry of `kind`, oldest first.
  std::vector<LibraryItem> library(LibraryKind kind);
  /// The entry `id` of `kind`, if any.
  std::optional<LibraryItem> library_item(LibraryKind kind, std::int64_t id);
  /// The id of the entry of `kind` called `name`, if any.
  std::optional<std::int64_t> library_find(LibraryKind kind, std::string_view name);
  /// Adds an entry and returns its id; throws StoreError when the name is taken (check library_find()).
  std::int64_t add_run(const SavedRun& run);
  std::int64_t add_rules(const SavedRules& rules);
  std::int64_t add_saved_session(const SavedSession& session);
  /// The JSON of entry `id`, if there is one.
  std::optional<SavedRun> run(std::int64_t id);
  std::optional<SavedRules> rules(std::int64_t id);
  std::optional<SavedSession> saved_session(std::int64_t id);
  /// `psplab run --save`: the run and its rule set (its run_id set to the run's id), replacing the
  /// entries of the same names, in one transaction. Returns their ids {run, rules}.
  std::pair<std::int64_t, std::int64_t> put_run_with_rules(const SavedRun& run, SavedRules rules);
  /// Renames entry `id`; false when there is none. Throws StoreError when the name is taken.
  bool rename_library_item(LibraryKind kind, std::int64_t id, std::string_view name);
  /// Removes entry `id`; false when there is none. A removed run's rule sets stay, without their run.
  bool remove_library_item(LibraryKind kind, std::int64_t id);

 private:
  SqliteDb db_;
};

}  // namespace psplab::store
