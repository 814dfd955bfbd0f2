#include "server/store/store.hpp"

#include <system_error>

#include "server/store/schema.hpp"

namespace psplab::store {
namespace {

std::filesystem::path prepare_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw StoreError(dir, "cannot create the data folder: " + ec.message());
  if (!std::filesystem::is_directory(dir)) throw StoreError(dir, "is not a folder");
  const std::filesystem::path file = dir / Store::kFileName;
  // an empty file would be taken for a new store and rewritten: someone's file, or one cut short
  if (std::filesystem::exists(file, ec) && std::filesystem::is_regular_file(file, ec) &&
      std::filesystem::file_size(file, ec) == 0 && !ec)
    throw StoreError(file, "is empty (0 bytes): no psplab store; move it away or use another --data folder");
  return file;
}

}  // namespace

Store::Store(const std::filesystem::path& dir, int schema) : db_(prepare_folder(dir)) {
  db_.exec("PRAGMA locking_mode = EXCLUSIVE");
  const std::string journal = db_.scalar("PRAGMA journal_mode = WAL").value_or("");
  if (journal != "wal") throw StoreError(db_.file(), "cannot use the WAL journal (got '" + journal + "')");
  db_.exec("PRAGMA synchronous = NORMAL");
  db_.exec("BEGIN IMMEDIATE; COMMIT");  // takes the exclusive lock now, not at the first write
  const std::string check = db_.scalar("PRAGMA quick_check").value_or("");
  if (check != "ok") throw StoreError(db_.file(), "the database is corrupt (integrity check: " + check + ")");
  check_schema(db_);  // the tables of the version it says it has
  migrate(db_, schema < 0 ? kSchemaVersion : schema);
  std::error_code error;
  const std::uintmax_t free = std::filesystem::space(db_.file().parent_path(), error).available;
  if (!error && free < kMinFreeBytes)
    throw StoreError(db_.file(),
                     "the disk is full: " + std::to_string(free >> 10) + " KiB free, the store needs at least " +
                         std::to_string(kMinFreeBytes >> 10) + " KiB (free some space or choose another --data)",
                     true);
}

int Store::schema_version() { return store::schema_version(db_); }

std::optional<std::string> Store::meta(std::string_view key) {
  Statement s(db_, "SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void Store::set_meta(std::string_view key, std::string_view value) {
  Statement(db_, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)").bind(1, key).bind(2, value).run();
}

void Store::put_session(const SessionRecord& r) {
  Statement(db_,
            "INSERT OR REPLACE INTO sessions (id, serial, name, token_hash, step, time, checkpoint, export) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, r.id)
      .bind(2, r.serial)
      .bind(3, r.name)
      .bind(4, r.token_hash)
      .bind(5, r.step)
      .bind(6, r.time)
      .bind(7, r.checkpoint)
      .bind(8, r.export_scenario)
      .run();
}

void Store::remove_session(std::string_view id) {
  Statement(db_, "DELETE FROM sessions WHERE id = ?").bind(1, id).run();
}

std::vector<SessionRecord> Store::sessions() {
  Statement s(db_, "SELECT id, serial, name, token_hash, step, time, checkpoint, export FROM sessions ORDER BY serial");
  std::vector<SessionRecord> out;
  while (s.step())
    out.push_back({s.text(0), s.integer(1), s.text(2), s.text(3), s.integer(4), s.real(5), s.text(6), s.text(7)});
  return out;
}

void Store::put_challenge(const ChallengeRecord& r) {
  Statement(db_, "INSERT OR REPLACE INTO challenges (id, state, scenario, results) VALUES (?, ?, ?, ?)")
      .bind(1, r.id)
      .bind(2, r.state)
      .bind(3, r.scenario)
      .bind(4, r.results)
      .run();
}

std::optional<ChallengeRecord> Store::latest_challenge() {
  Statement s(db_, "SELECT id, state, scenario, results FROM challenges ORDER BY id DESC LIMIT 1");
  if (!s.step()) return std::nullopt;
  return ChallengeRecord{s.integer(0), s.text(1), s.text(2), s.text(3)};
}

}  // namespace psplab::store
