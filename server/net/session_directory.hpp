#pragma once
// The class's sessions beside the main one (docs/protocol.md, "Sessions"): each student session is a
// live::LiveSession of its own (its own simulation thread, robots, ghosts, events) with its own REST
// routes and socket hub, and its own token. The directory answers /api/v1/sessions (create, list,
// delete; the teacher's rights), routes /api/v1/sessions/{id}/… to that session's routes after the
// rights check, and finds the hub of /ws?session={id}. The main session keeps its plain /api/v1/…
// and /ws; its id here is "main". Beast-free.
#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "server/live/history_recorder.hpp"
#include "server/live/live_session.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_checkpoint.hpp"
#include "server/net/access.hpp"
#include "server/net/api_routes.hpp"
#include "server/net/class_challenge.hpp"
#include "server/net/origin_policy.hpp"
#include "server/net/stream_hub.hpp"

namespace psplab::net {

/// The main session's id in /api/v1/sessions and ?session=.
inline constexpr std::string_view kMainSessionId = "main";
/// Most characters of a session's name.
inline constexpr std::size_t kMaxSessionName = 60;

/// What the directory needs; everything outlives it.
struct DirectoryContext {
  live::LiveSession& main;        ///< the teacher's session
  ApiRoutes& main_api;
  StreamHub& main_hub;
  live::HistoryRecorder& recorder;  ///< records every student session's history beside the main one's
  live::LiveConfig config;        ///< how a student session runs (scenario: the main one's start)
  const AccessPolicy& access;     ///< the server's rule: its token is the teacher's
  const OriginPolicy& origins;
  RateLimiter& limiter;
  NetMetrics& metrics;
  std::chrono::steady_clock::time_point started;
  std::function<void(const std::string&)> log;
  std::size_t max_sessions = 40;  ///< student sessions at most (--max-sessions)
  /// The class link's code (/join?class=CODE): a body {"name", "class": CODE} creates a session
  /// forked from the main one without the teacher's token (a student joining).
  std::string class_code;
  /// Called with a student session's id after DELETE /sessions/{id} removed it (may be empty).
  std::function<void(const std::string&)> removed;
};

class SessionDirectory {
 public:
  using Done = std::function<void(HttpResponse)>;
  explicit SessionDirectory(DirectoryContext context);
  ~SessionDirectory();  ///< stops every student session
  SessionDirectory(const SessionDirectory&) = delete;
  SessionDirectory& operator=(const SessionDirectory&) = delete;

  /// Socket commands of a student's socket come back through `site` (set once, before serving).
  void set_site(HttpHandler& site) { site_ = &site; }
  /// Restores saved session `id` of the library (library_routes.hpp) for `from: {"saved": ID}`;
  /// throws ApiError (404 naming from.saved, …).
  using SavedSessions = std::function<live::RestoredStart(std::int64_t id)>;
  /// Where `from: {"saved": ID}` finds saved sessions (set once, before serving; unset: refused).
  void set_saved_sessions(SavedSessions saved) { saved_ = std::move(saved); }

  /// True when `path` is /api/v1/sessions or below, or /api/v1/challenge: handle() answers it.
  static bool owns(std::string_view path);
  /// The methods a path below /api/v1/sessions answers (a session's route: as `api` answers it).
  static std::string allowed_methods(std::string_view path, const ApiRoutes& api);
  /// Answers /api/v1/sessions… (create, list in the order of creation, one session, delete, or a
  /// route of one session).
  void handle(const HttpRequest& request, Done done);
  /// 403 when a write to the main session's routes carries a student's token (it writes its own
  /// session only); nothing otherwise.
  std::optional<HttpResponse> check_main_write(const HttpRequest& request) const;
  /// The hub of session `id` ("main" or a student session) and what keeps it alive while a socket
  /// uses it; a null hub if there is no such session.
  struct StreamTarget {
    StreamHub* hub = nullptr;
    std::shared_ptr<const void> keep;
  };
  StreamTarget stream(const std::string& id);
  /// The live session `id` ("main" or a student session) and what keeps it alive while it is used;
  /// a null session if there is no such session.
  struct SessionTarget {
    live::LiveSession* session = nullptr;
    std::shared_ptr<const void> keep;
  };
  SessionTarget find(const std::string& id);
  /// 401/403 unless `request` may do what needs the teacher's token: `what` ("changing the library")
  /// is named in the refusal of a student's token. Nothing when it may.
  std::optional<HttpResponse> check_teacher(const HttpRequest& request, std::string_view what) const;
  /// Every hub (main first), for the transport's timer.
  std::vector<StreamTarget> hubs();
  /// Student sessions now.
  std::size_t size() const;
  /// The teacher's view of the class, one text message for every class socket:
  /// {"type": "class", "gains_locked", "sessions": [list() entries + "path": [[x, y] tool positions
  /// [m] of the main robot over the last 4 s, 40 of them]]}.
  std::string class_message() const;
  const std::string& class_code() const { return context_.class_code; }
  /// PATCH /sessions {"gains_locked"}: students' writes to their controller are refused.
  bool locked() const;
  /// Sets what PATCH /sessions {"gains_locked"} sets (a restart restores it).
  void lock_gains(bool locked);
  ClassChallenge& challenge() { return challenge_; }
  const ClassChallenge& challenge() const { return challenge_; }

  /// A student session brought back from the store (session_keeper.hpp): its id, name, token hash
  /// and place in the list as they were, its robots from its last checkpoint.
  struct RestoredSession {
    std::string id, name, token_hash;
    std::uint64_t serial = 0;
    live::LiveConfig config;                    ///< the student sessions' config, paused and speed as stored
    std::shared_ptr<live::ScenarioStart> start;  ///< the robots at the checkpoint's step
  };
  /// Builds, starts and lists a restored session (before the server serves). Throws what building
  /// its session throws.
  void restore(RestoredSession restored);
  /// A student session as the store keeps it.
  struct Member {
    std::string id, name, token_hash;
    std::uint64_t serial = 0;
    live::LiveSession* session = nullptr;
    std::shared_ptr<const void> keep;  ///< keeps the session alive while it is used
  };
  /// Every student session now, in the order they were made.
  std::vector<Member> members() const;

  struct Entry;

 private:
  /// Answers through `done` or throws ApiError before it used it.
  void create(const nlohmann::json& body, Done& done);
  /// `from: {"saved": ID}`: a session restored from the library's saved session, at its step, paused
  /// and speed as saved (answers through `done` or throws ApiError before it used it).
  void start_from_saved(std::string name, live::LiveConfig config, const nlohmann::json& id, Done& done);
  /// Builds, starts and registers a session of `config` (from `start` when given: a fork), then
  /// answers 201 {"id", "name", "token", "url"}.
  void start_entry(std::string name, live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start, Done done);
  /// Builds and starts a session's entry (not yet listed). Throws what building the session throws.
  std::shared_ptr<Entry> build_entry(const std::string& id, std::string name, std::string token_hash,
                                     live::LiveConfig config, std::shared_ptr<live::ScenarioStart> start);
  /// Lists `entry` as the session with this serial (under mutex_).
  void register_entry(const std::shared_ptr<Entry>& entry, std::uint64_t serial);
  nlohmann::json list(bool with_paths = false) const;
  nlohmann::json describe(const std::string& id, live::LiveSession& session, StreamHub& hub,
                          const std::string& name, bool with_path = false) const;
  void remove(const std::string& id, Done done);
  /// GET /api/v1/challenge (JSON or ?format=csv), POST {"scenario"} (the teacher): starts it.
  void challenge(const HttpRequest& request, Done& done);
  /// Refuses a write of another session's student, or a teacher's action by a student.
  /// `inner` is the route below the session ("/controller"): a locked class refuses a student's
  /// writes to its gains.
  /// `needs` names what a teacher-only refusal is for.
  std::optional<HttpResponse> check_rights(const HttpRequest& request, const std::string& target,
                                           bool teacher_only, std::string_view inner = {},
                                           std::string_view needs = "creating and removing sessions") const;
  /// True when a student's token asks to branch its own session (from {"session": its id, "at_step"}):
  /// a student may branch the session it writes without the teacher's token.
  bool branches_own_session(const HttpRequest& request, const nlohmann::json& body) const;
  /// Frees removed sessions nobody uses any more (never on a session's own threads).
  void collect();

  DirectoryContext context_;
  HttpHandler* site_ = nullptr;
  SavedSessions saved_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;  ///< by id
  std::map<std::string, std::string> student_hashes_;      ///< store::token_hash() of a token → session id
  std::vector<std::shared_ptr<Entry>> retired_;            ///< removed, freed by collect()
  std::size_t creating_ = 0;                               ///< forks under way (count toward the limit)
  std::uint64_t serial_ = 0;                               ///< sessions created so far
  bool gains_locked_ = false;
  ClassChallenge challenge_;                              ///< PATCH /sessions {"gains_locked"}: students' gains fixed
};

}  // namespace psplab::net
