#pragma once
// The REST API under /api/v1 (docs/protocol.md, GET /api/v1/openapi.json): routing, method
// checks (405 with Allow), access (401/403), rate limit (429), JSON bodies (415/400), and each
// endpoint on top of a live::LiveSession. Beast-free: works on HttpRequest/HttpResponse.
#include <chrono>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "server/live/history_recorder.hpp"
#include "server/live/live_session.hpp"
#include "server/net/access.hpp"
#include "server/net/demo_library.hpp"
#include "server/net/metrics.hpp"
#include "server/net/rate_limit.hpp"
#include "server/net/services.hpp"

namespace psplab::net {

/// The prefix of every REST path.
inline constexpr std::string_view kApiPrefix = "/api/v1";

/// What the routes work on; everything outlives the router.
struct ApiContext {
  live::LiveSession& session;
  const live::SessionHistory& history;     ///< the session's, for GET /history?window=
  const live::HistoryRecorder& recorder;   ///< every session's history figures, for /metrics
  const AccessPolicy& access;
  RateLimiter& limiter;
  NetMetrics& metrics;
  std::chrono::steady_clock::time_point started;  ///< server start, for /healthz uptime
  const DemoLibrary* demos = nullptr;             ///< GET /demos (null: none)
};

/// Answers requests whose path starts with kApiPrefix.
class ApiRoutes {
 public:
  using Done = std::function<void(HttpResponse)>;
  explicit ApiRoutes(ApiContext context);
  ~ApiRoutes();
  ApiRoutes(const ApiRoutes&) = delete;
  ApiRoutes& operator=(const ApiRoutes&) = delete;

  /// Answers `request` (path below kApiPrefix); `done` runs once, maybe later on another thread.
  void handle(const HttpRequest& request, Done done);

  /// The methods `path` (below kApiPrefix) answers, "GET, HEAD, POST"; "" when there is no such endpoint.
  std::string allowed_methods(std::string_view path) const;

  /// One route, for the table and for tests.
  struct Route;

 private:
  struct Call;
  void dispatch(const Route& route, Call call);
  /// Parses `op` with `body`, submits it and answers with the reply shaped by `shape`.
  void command(std::string_view op, const nlohmann::json& body, Done done,
               std::function<nlohmann::json(const live::Reply&)> shape = {});
  /// Submits `cmd` and answers with the reply shaped by `shape` (default: the change body).
  void submit(live::Command cmd, Done done, std::function<nlohmann::json(const live::Reply&)> shape = {});

  // Endpoints (each answers through call.done).
  void get_state(Call& call);
  void get_history(Call& call);
  void get_config(Call& call);
  void get_trajectory(Call& call);
  void get_controller(Call& call);
  void get_disturbances(Call& call);
  void post_disturbance(Call& call);
  void get_ghosts(Call& call);
  void get_sim(Call& call);
  void get_events(Call& call);
  void post_scenario(Call& call);
  void get_demos(Call& call);
  void get_demo(Call& call);
  void get_healthz(Call& call);
  void get_metrics(Call& call);

  ApiContext context_;
  std::vector<Route> routes_;
};

/// A JSON response with `status`.
HttpResponse json_response(int status, const nlohmann::json& body);
/// The error response for a refused command.
HttpResponse command_error_response(const live::CommandError& error);

}  // namespace psplab::net
