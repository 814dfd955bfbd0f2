#pragma once
// /api/v1/library/…: the library of saved runs, rule sets and sessions that the store keeps
// (docs/protocol.md, "The library"). Lists, entries and their files are open to everyone; saving
// (from a live session through its queue, or an uploaded scenario or rules file, checked exactly as
// POST /session/scenario and PUT /controller/snapshot check them), renaming and deleting need the
// teacher's token. Loading goes through the target session's own route, with its rights and checks:
// a rule set warm-starts a session's controller (PUT …/controller/snapshot), a run is replayed
// (POST …/session/scenario), and a saved session is forked into a new student session (POST
// /api/v1/sessions {"from": {"saved": ID}}, which restore() serves). Every use of the store runs on
// its writer's thread (StoreWriter::call from the HTTP handler, or a job posted from a session's
// worker); nothing waits on the simulation thread. Beast-free.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "server/live/live_session.hpp"
#include "server/live/session_checkpoint.hpp"
#include "server/net/http_message.hpp"
#include "server/net/session_directory.hpp"
#include "server/store/store_writer.hpp"

namespace psplab::net {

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

/// What the routes need; everything outlives them.
struct LibraryContext {
  store::StoreWriter& writer;               ///< every read and write of the library runs on its thread
  SessionDirectory& directory;              ///< the rights, the sessions to save from, and their routes to load into
  live::LiveSession& main;                  ///< checks uploaded scenarios and rules as the main session's routes do
  std::shared_ptr<const RobotModel> model;  ///< the server's robot, that saved sessions are restored onto
  std::function<void(const std::string&)> log;
};

class LibraryRoutes {
 public:
  using Done = std::function<void(HttpResponse)>;
  explicit LibraryRoutes(LibraryContext context) : context_(std::move(context)) {}

  /// True for /api/v1/library and every path below it.
  static bool owns(std::string_view path);
  /// The methods `path` answers ("GET, HEAD, POST"); "" when it is no endpoint.
  static std::string allowed_methods(std::string_view path);
  /// Answers a request whose path owns() holds; `done` runs once, maybe later on another thread.
  void handle(const HttpRequest& request, Done done);
  /// Saved session `id` restored onto the server's robot (SessionDirectory::SavedSessions). Throws
  /// ApiError: 404 naming from.saved when there is none, 409 when it no longer reads back.
  live::RestoredStart restore(std::int64_t id);

  /// The parts of a library path.
  struct Target;

 private:
  void get(const Target& t, const HttpRequest& request, Done& done);
  void post(const Target& t, const HttpRequest& request, Done& done);
  void patch(const Target& t, const HttpRequest& request, Done& done);
  void remove(const Target& t, const HttpRequest& request, Done& done);
  void load(const Target& t, const HttpRequest& request, Done& done);
  /// POST {"name", "session"}: the session's export (a run), snapshot (rules) or checkpoint (a session).
  void save_from_session(const Target& t, const HttpRequest& request, const std::string& name,
                         const nlohmann::json& body, Done& done);
  /// Forwards a request to a session's route (as its own client would send it), with `request`'s
  /// credentials and client.
  void forward(const HttpRequest& request, std::string method, std::string path, const nlohmann::json& body, Done done);

  LibraryContext context_;
};

}  // namespace psplab::net
