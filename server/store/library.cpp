#include "server/store/library.hpp"

#include <array>

#include "server/store/store.hpp"

namespace psplab::store {
namespace {

/// Where a kind lives: its table and the SQL of its entries' size in bytes.
struct Shelf {
  LibraryKind kind;
  std::string_view name, table, size, run_id;
};

constexpr std::array<Shelf, 3> kShelves = {{
    {LibraryKind::run, "runs", "library_runs", "length(CAST(scenario AS BLOB)) + length(CAST(summary AS BLOB))",
     "NULL"},
    {LibraryKind::rules, "rules", "library_rules", "length(CAST(rules AS BLOB))", "run_id"},
    {LibraryKind::session, "sessions", "library_sessions",
     "length(CAST(checkpoint AS BLOB)) + length(CAST(export AS BLOB))", "NULL"},
}};

const Shelf& shelf(LibraryKind kind) { return kShelves[static_cast<std::size_t>(kind)]; }

std::string select_items(LibraryKind kind, std::string_view where) {
  const Shelf& s = shelf(kind);
  return "SELECT id, name, source, created_at, " + std::string(s.size) + ", " + std::string(s.run_id) + " FROM " +
         std::string(s.table) + std::string(where) + " ORDER BY id";
}

LibraryItem read_item(const Statement& s) {
  LibraryItem item{s.integer(0), s.text(1), s.text(2), s.text(3), s.integer(4), std::nullopt};
  if (!s.is_null(5)) item.run_id = s.integer(5);
  return item;
}

/// Runs an INSERT … RETURNING id.
std::int64_t inserted_id(Statement& s) {
  s.step();
  const std::int64_t id = s.integer(0);
  s.run();
  return id;
}

}  // namespace

std::string_view library_kind_name(LibraryKind kind) { return shelf(kind).name; }

std::optional<LibraryKind> library_kind(std::string_view name) {
  for (const Shelf& s : kShelves)
    if (s.name == name) return s.kind;
  return std::nullopt;
}

std::vector<LibraryItem> Store::library(LibraryKind kind) {
  Statement s(db_, select_items(kind, ""));
  std::vector<LibraryItem> out;
  while (s.step()) out.push_back(read_item(s));
  return out;
}

std::optional<LibraryItem> Store::library_item(LibraryKind kind, std::int64_t id) {
  Statement s(db_, select_items(kind, " WHERE id = ?"));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_item(s);
}

std::optional<std::int64_t> Store::library_find(LibraryKind kind, std::string_view name) {
  Statement s(db_, "SELECT id FROM " + std::string(shelf(kind).table) + " WHERE name = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return s.integer(0);
}

std::int64_t Store::add_run(const SavedRun& r) {
  Statement s(db_, "INSERT INTO library_runs (name, source, scenario, summary) VALUES (?, ?, ?, ?) RETURNING id");
  s.bind(1, r.name).bind(2, r.source).bind(3, r.scenario).bind(4, r.summary);
  return inserted_id(s);
}

std::int64_t Store::add_rules(const SavedRules& r) {
  Statement s(db_, "INSERT INTO library_rules (name, source, rules, run_id) VALUES (?, ?, ?, ?) RETURNING id");
  s.bind(1, r.name).bind(2, r.source).bind(3, r.rules);
  if (r.run_id)
    s.bind(4, *r.run_id);
  else
    s.bind_null(4);
  return inserted_id(s);
}

std::int64_t Store::add_saved_session(const SavedSession& r) {
  Statement s(db_,
              "INSERT INTO library_sessions (name, source, step, time, checkpoint, export) VALUES (?, ?, ?, ?, ?, ?) "
              "RETURNING id");
  s.bind(1, r.name).bind(2, r.source).bind(3, r.step).bind(4, r.time).bind(5, r.checkpoint).bind(6, r.export_scenario);
  return inserted_id(s);
}

std::optional<SavedRun> Store::run(std::int64_t id) {
  Statement s(db_, "SELECT name, source, scenario, summary FROM library_runs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return SavedRun{s.text(0), s.text(1), s.text(2), s.text(3)};
}

std::optional<SavedRules> Store::rules(std::int64_t id) {
  Statement s(db_, "SELECT name, source, rules, run_id FROM library_rules WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  SavedRules r{s.text(0), s.text(1), s.text(2), std::nullopt};
  if (!s.is_null(3)) r.run_id = s.integer(3);
  return r;
}

std::optional<SavedSession> Store::saved_session(std::int64_t id) {
  Statement s(db_, "SELECT name, source, step, time, checkpoint, export FROM library_sessions WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return SavedSession{s.text(0), s.text(1), s.integer(2), s.real(3), s.text(4), s.text(5)};
}

std::pair<std::int64_t, std::int64_t> Store::put_run_with_rules(const SavedRun& run, SavedRules rules) {
  Transaction t(db_);
  if (const auto old = library_find(LibraryKind::run, run.name)) remove_library_item(LibraryKind::run, *old);
  if (const auto old = library_find(LibraryKind::rules, rules.name)) remove_library_item(LibraryKind::rules, *old);
  const std::int64_t run_id = add_run(run);
  rules.run_id = run_id;
  const std::int64_t rules_id = add_rules(rules);
  t.commit();
  return {run_id, rules_id};
}

bool Store::rename_library_item(LibraryKind kind, std::int64_t id, std::string_view name) {
  Statement(db_, "UPDATE " + std::string(shelf(kind).table) + " SET name = ? WHERE id = ?")
      .bind(1, name)
      .bind(2, id)
      .run();
  return db_.changes() > 0;
}

bool Store::remove_library_item(LibraryKind kind, std::int64_t id) {
  Statement(db_, "DELETE FROM " + std::string(shelf(kind).table) + " WHERE id = ?").bind(1, id).run();
  const bool removed = db_.changes() > 0;
  if (removed && kind == LibraryKind::run)
    Statement(db_, "UPDATE library_rules SET run_id = NULL WHERE run_id = ?").bind(1, id).run();
  return removed;
}

}  // namespace psplab::store
