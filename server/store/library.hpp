#pragma once
// The library's records (schema version 3): saved runs, saved rule sets and saved sessions, each a
// named entry of JSON texts that the store keeps as they were given (what they mean is net/'s and
// live/'s business: the store does not parse them). Names are unique within a kind. The Store
// methods that read and write them are declared in store.hpp and defined in library.cpp.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace psplab::store {

/// The library's three shelves.
enum class LibraryKind { run, rules, session };

/// "runs", "rules" or "sessions": the kind's segment in /api/v1/library/{kind}.
std::string_view library_kind_name(LibraryKind kind);
/// The kind a segment names, none for another one.
std::optional<LibraryKind> library_kind(std::string_view name);

/// One entry as listed (without its JSON).
struct LibraryItem {
  std::int64_t id = 0;                 ///< 1, 2, … within its kind, never reused
  std::string name;                    ///< unique within its kind
  std::string source;                  ///< where it came from: "upload", "session main at step N", "psplab run FILE"
  std::string created;                 ///< ISO 8601 UTC with milliseconds, "2026-12-18T02:07:22.123Z"
  std::int64_t size = 0;               ///< bytes of its JSON texts
  std::optional<std::int64_t> run_id;  ///< a rule set's run (the saved run it came from), if any
};

/// A saved run: a scenario file and what it scored.
struct SavedRun {
  std::string name, source;
  std::string scenario;  ///< JSON text: a scenario file (psplab run's, or a session's export)
  std::string summary;   ///< JSON text: psplab run's score, or a session's figures when it was saved
};

/// A saved rule set: the three joints' rules, as GET /controller/snapshot and rules.json give them.
struct SavedRules {
  std::string name, source;
  std::string rules;                   ///< JSON text: [rule set ×3]
  std::optional<std::int64_t> run_id;  ///< the saved run it came from, if any
};

/// A saved session: its full state at one step and its scenario so far.
struct SavedSession {
  std::string name, source;
  std::int64_t step = 0;        ///< the checkpoint's step
  double time = 0;              ///< its simulated time [s]
  std::string checkpoint;       ///< JSON text: live/session_checkpoint.hpp's format
  std::string export_scenario;  ///< JSON text: its scenario export up to that step
};

}  // namespace psplab::store
