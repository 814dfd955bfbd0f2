#pragma once
// The class's library of saved runs, rule sets and sessions that the store keeps (docs/protocol.md,
// "The library"), as calls: list, read, upload (checked exactly as a session's scenario load and
// rule snapshot are), save from a live session (through its queue), rename, delete, and load — a
// rule set warm-starts a session's controller and a run is replayed through Classroom::submit (so
// the caller's rights and the gains lock hold as for any controller change), and a saved session
// is made into a new session through Classroom::create. Every use of the store runs on its
// writer's thread; nothing waits on the simulation thread. No HTTP.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>

#include "server/classroom/classroom.hpp"
#include "server/store/store.hpp"
#include "server/store/store_writer.hpp"

namespace psplab::classroom {

/// Most characters (UTF-8 code points) of an entry's name.
inline constexpr std::size_t kMaxLibraryName = 80;
/// Most entries of each kind (runs, rule sets, sessions).
inline constexpr std::size_t kMaxLibraryEntries = 100;
/// Most bytes of one entry's JSON texts (a session's checkpoint and export together; an upload is
/// held to the request body limit first).
inline constexpr std::size_t kMaxLibraryEntryBytes = std::size_t{16} << 20;

/// An entry's name from `value`: a string of 1 to kMaxLibraryName characters without control
/// characters (`psplab run --save NAME` is held to it too). Throws InputError naming `field`.
std::string library_entry_name(const nlohmann::json& value, const std::string& field);

/// An entry or a refusal, handed over once.
using EntryDone = std::function<void(std::variant<nlohmann::json, Refusal>)>;

/// What the library needs; everything outlives it.
struct LibraryContext {
  store::StoreWriter& writer;               ///< every read and write of the library runs on its thread
  Classroom& classroom;                     ///< the rights, the sessions to save from and to load into
  std::shared_ptr<const RobotModel> model;  ///< the server's robot, that saved sessions are restored onto
  std::function<void(const std::string&)> log;
};

class Library {
 public:
  explicit Library(LibraryContext context) : context_(std::move(context)) {}

  /// {"runs": [items], "rules": […], "sessions": […], "limits": {"entries", "name", "entry_bytes"}}.
  nlohmann::json overview() const;
  /// {"kind", "entries": [items], "max"}.
  nlohmann::json list(store::LibraryKind kind) const;
  /// Entry `id` with its JSON (a run's scenario and summary, a rule set's rules, a saved session's
  /// step, time, checkpoint and export). Throws Refused (not_found naming path.id).
  nlohmann::json entry(store::LibraryKind kind, std::int64_t id) const;
  /// What a download holds: a run's scenario, a rule set's rules.json, a saved session's export.
  struct File {
    std::string file_name;  ///< the entry's name in [A-Za-z0-9._-] with .scenario.json or .rules.json
    nlohmann::json content;
  };
  File file(store::LibraryKind kind, std::int64_t id) const;

  /// The teacher uploads a scenario (a run) or a rules file (a rule set); returns its item.
  nlohmann::json upload(const Caller& caller, store::LibraryKind kind, const std::string& name,
                        const nlohmann::json& content);
  /// The teacher saves session `session` as it is now: its export and figures (a run), the rules of
  /// `robot` (a rule set) or its full state (a session). `done` gets the item.
  void save(const Caller& caller, store::LibraryKind kind, const std::string& name, const std::string& session,
            live::RobotId robot, EntryDone done);
  /// The teacher renames entry `id`; returns its item.
  nlohmann::json rename(const Caller& caller, store::LibraryKind kind, std::int64_t id, const std::string& name);
  /// The teacher deletes entry `id`.
  void remove(const Caller& caller, store::LibraryKind kind, std::int64_t id);
  /// Loads run or rule set `id` into session `session` (a rule set into `robot`, or every joint of
  /// the main robot) as a controller change of `caller`: the reply of the session's command.
  void load(const Caller& caller, store::LibraryKind kind, std::int64_t id, const std::string& session,
            const nlohmann::json& robot, live::ReplyHandler on_reply);
  /// Makes saved session `id` into a new session called `name` (the teacher's right).
  void load_session(const Caller& caller, std::int64_t id, std::string name, CreateDone done);
  /// Saved session `id` restored onto the server's robot (Classroom's SavedSessions). Throws
  /// Refused: not_found naming from.saved when there is none, conflict when it no longer reads back.
  live::RestoredStart restore(std::int64_t id) const;

 private:
  LibraryContext context_;
};

}  // namespace psplab::classroom
