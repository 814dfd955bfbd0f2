#pragma once
// The REST routes of one session (docs/protocol.md, GET /api/v1/openapi.json): its state, history,
// config, trajectory, controller, disturbances, actions, simulation control, ghosts, scenario,
// events, health and metrics, with the server's schema, OpenAPI document and demos. Each is added
// twice: under /api/v1/… for the main session and under /api/v1/sessions/{session}/… for any
// session of the class. A write parses its body into a typed live::Command and hands it to
// Classroom::submit, which decides the caller's right on that command. Beast-free.
#include <chrono>

#include "server/classroom/classroom.hpp"
#include "server/classroom/demo_library.hpp"
#include "server/live/history_recorder.hpp"
#include "server/net/metrics.hpp"
#include "server/net/router.hpp"

namespace psplab::net {

/// What the session routes work on; everything outlives the router.
struct SessionRoutesContext {
  classroom::Classroom& classroom;
  const live::HistoryRecorder& recorder;  ///< every session's history figures, for /metrics
  NetMetrics& metrics;
  std::chrono::steady_clock::time_point started;  ///< server start, for /healthz uptime
  const classroom::DemoLibrary* demos = nullptr;  ///< GET /demos (null: none)
  const store::StoreWriter* store = nullptr;      ///< the store's writes, for /healthz and /metrics (null: none)
};

/// Adds the session routes for the main session and for /sessions/{session}/….
void add_session_routes(Router& router, const SessionRoutesContext& context);

/// {"step", "time", "event_seq"} of a change, with the reply's own fields.
nlohmann::json change_body(const live::Reply& reply);
/// The error response for a refused command.
HttpResponse command_error_response(const live::CommandError& error);

}  // namespace psplab::net
