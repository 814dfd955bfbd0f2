#pragma once
// The class (docs/protocol.md, "Sessions"): the teacher's main session and the students' sessions
// beside it, each a live::LiveSession of its own on the server's one loop. The classroom keeps the
// roster (ids, names, hashed tokens, the class code), decides who may do what on typed calls
// (rights.hpp), makes sessions (a student joining, a fork, a branch from the past, a scenario, a
// saved session), holds the gains lock, starts the challenge and describes the class for the
// teacher's view. Every write to a session goes through submit(), which decides the caller's right
// on the command's type before it reaches the session's queue. It speaks no HTTP: server/net
// translates requests and socket messages into these calls and the refusals into statuses.
//
// Implemented across roster.cpp (the roster, identify, submit, remove), forks.cpp (new sessions),
// class_view.cpp (the teacher's figures) and challenge_start.cpp.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "server/classroom/access.hpp"
#include "server/classroom/class_challenge.hpp"
#include "server/classroom/code_guard.hpp"
#include "server/classroom/refusal.hpp"
#include "server/classroom/rights.hpp"
#include "server/live/history_recorder.hpp"
#include "server/live/live_session.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_checkpoint.hpp"

namespace psplab::classroom {

/// Most characters of a session's name.
inline constexpr std::size_t kMaxSessionName = 60;

/// What the transport attaches to a session (its socket hub): made when the session is built,
/// before it starts; closed when the session is removed; freed after the session stopped.
class Attachment {
 public:
  virtual ~Attachment() = default;
  /// Sockets watching the session now.
  virtual std::size_t clients() = 0;
  /// The session was removed: its watchers are told and let go.
  virtual void close(const std::string& reason) = 0;
};
/// Makes session `id`'s attachment (it may set the session's event handler).
using Attach = std::function<std::shared_ptr<Attachment>(const std::string& id, live::LiveSession& session)>;

/// A session as the classroom lends it: valid while `keep` is held.
struct Member {
  std::string id, name, token_hash;  ///< the main session: "main", "teacher", ""
  std::uint64_t serial = 0;          ///< order of creation (the main session: 0)
  live::LiveSession* session = nullptr;
  const live::SessionHistory* history = nullptr;
  Attachment* attachment = nullptr;  ///< null until set_attach()
  std::shared_ptr<const void> keep;
};

/// Where a new session starts.
struct FromSession {  ///< a fork of a session as it is now
  std::string session;
};
struct FromPast {  ///< a branch of a session at one step of its past
  std::string session;
  std::int64_t at_step = 0;
};
struct FromScenario {  ///< a scenario file (held to what the main session may load)
  nlohmann::json scenario;
};
struct FromSaved {  ///< a saved session of the library
  std::int64_t id = 0;
};
using Origin = std::variant<FromSession, FromPast, FromScenario, FromSaved>;

/// A session to make: its name (checked by session_name()), where it starts and, for a student
/// who joins with the class link, the code it typed.
struct NewSession {
  std::string name;
  Origin from = FromSession{std::string(kMainSessionId)};
  std::optional<std::string> class_code;
  std::string address;  ///< the caller's address, that wrong class codes back off (CodeGuard)
};
/// A session made: its token is only here (the store keeps its hash).
struct Created {
  std::string id, name, token;
};
using CreateDone = std::function<void(std::variant<Created, Refusal>)>;

/// Makes a new session durable before its creation is answered: runs `then` once the store holds
/// the session (its id, name, token hash and a first checkpoint), with the refusal when the store
/// could not keep it (full or failing), nullopt otherwise (kept, or not taken: the session stopped).
using Kept = std::function<void(std::optional<Refusal> failure)>;
using Persist = std::function<void(const Member& member, Kept then)>;

/// Restores saved session `id` of the library; throws Refused (not_found, conflict).
using SavedSessions = std::function<live::RestoredStart(std::int64_t id)>;

/// A session's name from `value`: a string of 1 to kMaxSessionName characters (UTF-8 code points)
/// without control characters. Throws Refused naming `field`.
std::string session_name(const nlohmann::json& value, const std::string& field = "name");
/// Code points of UTF-8 text (the bytes that start one).
std::size_t utf8_characters(std::string_view text);

/// What the classroom needs; everything outlives it.
struct ClassroomContext {
  live::LiveSession& main;  ///< the teacher's session
  const live::SessionHistory& main_history;
  live::HistoryRecorder& recorder;  ///< records every student session's history beside the main one's
  live::LiveConfig config;          ///< how a student session runs (scenario: the main one's start)
  const AccessPolicy& access;       ///< the server's rule: its token is the teacher's
  std::size_t max_sessions = 40;    ///< student sessions at most (--max-sessions)
  /// Sessions a student may branch from its own (and from those branches) at once
  /// (--max-branches-per-student), so that one student cannot fill the class.
  std::size_t max_branches_per_student = 3;
  /// Robots the simulation thread may step (--max-robots): every session's own robot and its
  /// ghosts, the main session's included. A ghost, a scenario or a session beyond it is refused.
  std::size_t max_robots = SIZE_MAX;
  std::string class_code;  ///< the class link's code (/join?class=CODE)
  std::function<void(const std::string&)> log;
  /// Called with a student session's id after remove() removed it (may be empty).
  std::function<void(const std::string&)> removed;
};

class Classroom {
 public:
  explicit Classroom(ClassroomContext context);
  ~Classroom();  ///< stops every student session
  Classroom(const Classroom&) = delete;
  Classroom& operator=(const Classroom&) = delete;

  /// How each session is attached, and the main session's attachment (once, before serving and
  /// before any session is restored).
  void set_attach(Attach attach, std::shared_ptr<Attachment> main_attachment);
  /// Where FromSaved finds saved sessions (once, before serving; unset: refused).
  void set_saved_sessions(SavedSessions saved) { saved_ = std::move(saved); }
  /// How a new session is made durable before its 201 (once, before serving; unset: not kept).
  void set_persist(Persist persist) { persist_ = std::move(persist); }

  // --- who ---
  /// The caller a token makes: the teacher's, a student's, none, or one the class does not know.
  Caller identify(std::optional<std::string_view> token) const;
  ClassSwitches switches() const;
  /// rights.hpp's decide() with this class's switches; throws the refusal.
  void require(const Caller& caller, Act act, std::string_view session,
               std::string_view what = "creating and removing sessions") const;

  // --- the roster ---
  /// Session `id` ("main" or a student's), or nothing.
  std::optional<Member> find(std::string_view id) const;
  /// find() that throws Refused (not_found naming `field`).
  Member get(std::string_view id, const std::string& field = "session") const;
  /// Every session: the main one first, then the students' in the order they were made.
  std::vector<Member> all() const;
  /// The student sessions, in the order they were made.
  std::vector<Member> members() const;
  /// An attached session: its attachment and what keeps it alive while it is used.
  struct Attached {
    Attachment* attachment = nullptr;
    std::shared_ptr<const void> keep;
  };
  /// Every session's attachment that is set, the main one's first, the rest in no particular order:
  /// what the stream timer walks a thousand times a second (no names copied, no sorting).
  std::vector<Attached> attachments() const;
  std::size_t size() const;  ///< student sessions now
  /// Robots stepped now (every session's and their ghosts), with those of sessions under way.
  std::size_t robots() const;
  const std::string& class_code() const { return context_.class_code; }
  /// Wrong class codes and backed-off attempts since the start (for /metrics).
  CodeFigures code_figures() const { return code_guard_.figures(); }
  bool locked() const;
  /// The teacher locks or unlocks the students' controllers.
  void lock_gains(const Caller& caller, bool locked);
  /// Sets the lock as the store kept it (at start).
  void restore_lock(bool locked);
  /// Removes student session `id` (the teacher); throws Refused.
  void remove(const Caller& caller, std::string_view id);

  /// A student session brought back from the store: its id, name, token hash and place in the list
  /// as they were, its robots from its last checkpoint.
  struct RestoredSession {
    std::string id, name, token_hash;
    std::uint64_t serial = 0;
    live::LiveConfig config;                     ///< the student sessions' config, paused and speed as stored
    std::shared_ptr<live::ScenarioStart> start;  ///< the robots at the checkpoint's step
  };
  /// Builds, starts and lists a restored session (before serving). Throws what building it throws.
  void restore(RestoredSession restored);

  // --- writes ---
  /// Submits `command` to session `session` once `caller` may do its act (act_of) there; the reply
  /// goes to `on_reply` on the session's worker. Throws Refused: the right, no such session, a full
  /// queue (queue_full) or a stopped session.
  void submit(const Caller& caller, std::string_view session, live::Command command, live::ReplyHandler on_reply);
  /// Makes a session: a student with the class code, a student's branch of its own session, or
  /// anything by the teacher. `done` runs once (maybe later, on a session's worker) unless this
  /// throws Refused first.
  void create(const Caller& caller, NewSession request, CreateDone done);

  // --- the teacher's view ---
  /// {"id", "name", "clients", "step", "time", "paused", "tool_error_rms_mm" (last kErrorWindow s),
  ///  "rules", "controller", "ghosts", "fault"} (+ "path": [[x, y]] of the last 4 s, 40 points).
  nlohmann::json describe(const Member& member, bool with_path = false) const;
  /// describe() of every session, main first.
  nlohmann::json list(bool with_paths = false) const;
  /// {"type": "class", "gains_locked", "sessions": list(true)}: one text message for every class socket.
  std::string class_message() const;

  // --- the challenge ---
  ClassChallenge& challenge() { return challenge_; }
  const ClassChallenge& challenge() const { return challenge_; }
  /// The teacher starts `scenario` as the class's challenge: every session loads it with its own
  /// controller and is scored headless. Returns the results so far. Throws Refused.
  nlohmann::json start_challenge(const Caller& caller, const nlohmann::json& scenario);

  struct Entry;

 private:
  /// Builds and starts a session's entry (not yet listed). Throws what building the session throws.
  std::shared_ptr<Entry> build_entry(const std::string& id, std::string name, std::string token_hash,
                                     live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start);
  /// Lists `entry` as the session with this serial (under mutex_).
  void register_entry(const std::shared_ptr<Entry>& entry, std::uint64_t serial);
  /// Builds, starts and lists a session of `config` (from `start` when given), then tells `done`.
  /// `owner`: the student session whose branch this is ("" for none; the new session owns itself
  /// when it is a student's joining).
  void start_entry(std::string name, live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start,
                   std::string owner, bool own, CreateDone done);
  /// The rights of `caller` to make `request`.
  void check_create(const Caller& caller, const NewSession& request);
  /// The student session a session's branches count against ("" for the main session's, the teacher's).
  std::string owner_of(std::string_view session) const;
  /// Frees removed sessions nobody uses any more (never on a session's own threads).
  void collect();
  /// One less session under way (a branch counted against `owner`'s quota while under way).
  void created_one(const std::string& owner);
  /// Throws Refused (conflict naming `field`) unless `adding` more robots in place of `replacing`
  /// fit max_robots.
  void check_robots(std::size_t adding, std::size_t replacing, const std::string& field) const;

  ClassroomContext context_;
  Attach attach_;
  std::shared_ptr<Attachment> main_attachment_;
  SavedSessions saved_;
  Persist persist_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>, std::less<>> entries_;  ///< by id
  std::map<std::string, std::string> student_hashes_;                   ///< token_hash() of a token → session id
  std::vector<std::shared_ptr<Entry>> retired_;                         ///< removed, freed by collect()
  std::size_t creating_ = 0;                                            ///< sessions under way (count toward the limit)
  std::map<std::string, std::size_t> pending_branches_;                 ///< students' branches under way, by owner
  std::size_t starting_robots_ = 0;  ///< robots of sessions being started (checked, not yet listed)
  std::uint64_t serial_ = 0;         ///< sessions made so far
  bool gains_locked_ = false;
  ClassChallenge challenge_;
  CodeGuard code_guard_;
};

}  // namespace psplab::classroom
