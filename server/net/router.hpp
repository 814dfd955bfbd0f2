#pragma once
// The one router of the REST API: a table of routes, each (method, path pattern, who may call it,
// whether it takes a JSON object body, handler). For every route alike it normalises the path
// (once, before any matching), answers 404 and 405 with Allow, HEAD as GET without the body, the
// methods of OPTIONS, identifies the caller from the bearer token (Classroom::identify), refuses a
// write without valid credentials (401 with WWW-Authenticate, 403), rate-limits what is not a plain
// read (429), parses the JSON body (depth, validity, an object where the route wants one) and turns
// what a handler throws into the API's error shape. Heavy routes run on HeavyWork, off the I/O
// threads, 503 `busy` when it is full. What a caller may do to which session is not
// decided here but on the typed call, by the classroom (rights.hpp). Beast-free.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/classroom/classroom.hpp"
#include "server/net/heavy_work.hpp"
#include "server/net/http_message.hpp"
#include "server/net/rate_limit.hpp"

namespace psplab::net {

/// The prefix of every REST path.
inline constexpr std::string_view kApiPrefix = "/api/v1";

using Done = std::function<void(HttpResponse)>;

/// Who may call a route (before the classroom's rights on the typed call).
enum class Who {
  anyone,   ///< a read: open, not rate-limited
  queued,   ///< a read that runs through a session's command queue: open, rate-limited
  writer,   ///< a write: valid credentials when the server needs a token; rate-limited
  teacher,  ///< the teacher's token (or open writes); rate-limited
};

/// One call of a route.
struct RouteCall {
  const HttpRequest& request;
  std::vector<std::string> params;  ///< the {…} segments of the pattern, in order
  nlohmann::json body;              ///< the parsed body ({} when there is none)
  classroom::Caller caller;
  Done done;
};

struct Route {
  std::string method;   ///< "GET" (answers HEAD too), "POST", …
  std::string pattern;  ///< "/api/v1/sessions/{session}/state": "{name}" matches one segment
  Who who = Who::anyone;
  bool object_body = false;  ///< the body must be a JSON object
  std::function<void(RouteCall&)> run;
  std::string what = {};  ///< Who::teacher: the act named in a student's refusal
  /// Expensive (a large reply or body): runs on the router's HeavyWork, not on the I/O thread.
  bool heavy = false;
};

/// RFC 3986's remove_dot_segments on a decoded path, with empty segments (doubled slashes) and a
/// trailing slash dropped: "/api/v1/sessions/A//./controller/" → "/api/v1/sessions/A/controller".
std::string normalise_path(std::string_view path);

/// The request body as JSON ({} when empty); 400 naming body when it nests deeper than the JSON
/// boundary allows, is not JSON, or (with `object`) is not an object.
nlohmann::json parse_json_body(const std::string& body, bool object);

class Router {
 public:
  Router(classroom::Classroom& classroom, RateLimiter& limiter) : classroom_(classroom), limiter_(limiter) {}
  void add(Route route) { routes_.push_back(std::move(route)); }
  /// Where heavy routes run (before serving; unset: on the caller's thread, as in unit tests).
  void set_heavy_work(HeavyWork* heavy) { heavy_ = heavy; }

  /// True when a route's pattern matches `path` (normalised) with some method.
  bool owns(std::string_view path) const { return !allowed(path).empty(); }
  /// The methods `path` answers ("GET, HEAD, POST"); "" when there is no such endpoint.
  std::string allowed(std::string_view path) const;
  /// Answers `request` (its path normalised); `done` runs once, maybe later on another thread.
  void handle(const HttpRequest& request, Done done) const;

 private:
  void dispatch(const Route& route, RouteCall& call) const;
  /// Identifies the caller and dispatches; `done` gets the error response of what it throws.
  void call_route(const Route& route, const HttpRequest& request, std::vector<std::string> params,
                  const Done& done) const;

  classroom::Classroom& classroom_;
  RateLimiter& limiter_;
  HeavyWork* heavy_ = nullptr;
  std::vector<Route> routes_;
};

}  // namespace psplab::net
