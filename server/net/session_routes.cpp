#include "server/net/session_routes.hpp"

#include <cmath>

#include "server/io/json_input.hpp"
#include "server/io/params_json.hpp"
#include "server/live/command_json.hpp"
#include "server/live/live_json.hpp"
#include "server/live/session_past.hpp"
#include "server/net/api_error.hpp"
#include "server/net/history_window.hpp"
#include "server/net/openapi.hpp"
#include "server/net/recording_route.hpp"

namespace psplab::net {
namespace {

using classroom::Member;
using nlohmann::json;

constexpr std::size_t kEventsMaxLimit = 10000;

/// One endpoint of a session: `run` gets the session the path names.
struct SessionRoute {
  std::string method;
  std::string path;  ///< below the session's prefix: "/state"
  Who who;
  std::function<void(const SessionRoutesContext&, const Member&, RouteCall&)> run;
  bool heavy = false;  ///< runs off the I/O threads (Route::heavy)
};

using Shape = std::function<json(const live::Reply&)>;

/// An integer query parameter in [lo, hi], or `fallback` when absent.
std::int64_t query_integer(const HttpRequest& r, const std::string& name, std::int64_t lo, std::int64_t hi,
                           std::int64_t fallback) {
  const auto it = r.query.find(name);
  return it == r.query.end() ? fallback : parse_integer_argument(it->second, "query." + name, lo, hi);
}

/// The path parameter {id} as a whole number ≥ 1.
std::int64_t path_id(const std::string& param) { return parse_integer_argument(param, "path.id", 1, INT64_MAX); }

/// {"robot": n} from ?robot=, or {} for the main robot.
json robot_query_body(const HttpRequest& r) {
  json body = json::object();
  if (r.query.contains("robot")) body["robot"] = query_integer(r, "robot", 0, 1'000'000'000, 0);
  return body;
}

const live::RobotView* find_robot(const live::SessionView& view, live::RobotId id) {
  for (const live::RobotView& r : view.robots)
    if (r.robot == id) return &r;
  return nullptr;
}

/// Submits `command` to the session as the caller (the classroom decides the right on its type)
/// and answers with the reply shaped by `shape` (default: the change body).
void submit(const SessionRoutesContext& c, const Member& m, RouteCall& call, live::Command command, Shape shape = {}) {
  c.classroom.submit(call.caller, m.id, std::move(command),
                     [done = call.done, shape = std::move(shape)](const live::Reply& reply) {
                       if (!reply.ok) return done(command_error_response(reply.error));
                       done(json_response(200, shape ? shape(reply) : change_body(reply)));
                     });
}

/// A route that parses `op` with the body.
auto op(std::string_view name) {
  return [name](const SessionRoutesContext& c, const Member& m, RouteCall& call) {
    submit(c, m, call, live::parse_command(name, call.body, m.session->action_context(), ""));
  };
}

/// A route that parses `op` with ?robot= and answers the reply's document.
auto robot_op(std::string_view name) {
  return [name](const SessionRoutesContext& c, const Member& m, RouteCall& call) {
    submit(c, m, call, live::parse_command(name, robot_query_body(call.request), m.session->action_context(), ""),
           [](const live::Reply& reply) { return reply.body; });
  };
}

/// A fixed document.
auto document(std::string text) {
  auto shared = std::make_shared<const std::string>(std::move(text));
  return [shared](const SessionRoutesContext&, const Member&, RouteCall& call) {
    HttpResponse r;
    r.body = *shared;
    call.done(std::move(r));
  };
}

void get_controller(const SessionRoutesContext&, const Member& m, RouteCall& call) {
  const auto robot =
      static_cast<live::RobotId>(query_integer(call.request, "robot", 0, 1'000'000'000, live::kMainRobot));
  const auto view = m.session->view();
  const live::RobotView* r = find_robot(*view, robot);
  if (!r) throw ApiError(404, "not_found", "no robot " + std::to_string(robot), "query.robot");
  json body = live::controller_json(r->controller);
  body["robot"] = robot;
  call.done(json_response(200, body));
}

void get_disturbances(const SessionRoutesContext&, const Member& m, RouteCall& call) {
  const double now = m.session->state().time;
  json list = json::array();
  for (const live::DisturbanceView& d : *m.session->view()->disturbances)
    list.push_back(live::disturbance_json(d, now));
  call.done(json_response(200, {{"disturbances", list}}));
}

void post_disturbance(const SessionRoutesContext& c, const Member& m, RouteCall& call) {
  submit(c, m, call, live::parse_command("disturbance", call.body, m.session->action_context(), ""),
         [](const live::Reply& reply) {
           json body = change_body(reply);
           if (const auto ids = reply.body.find("disturbance_ids");
               ids != reply.body.end() && ids->is_array() && !ids->empty())
             body["id"] = ids->front();
           return body;
         });
}

void get_ghosts(const SessionRoutesContext&, const Member& m, RouteCall& call) {
  json list = json::array();
  for (const live::RobotView& r : m.session->view()->robots) {
    if (r.robot == live::kMainRobot) continue;
    list.push_back({{"robot", r.robot},
                    {"controller", live::controller_json(r.controller)},
                    {"fault", r.fault.empty() ? json(nullptr) : json(r.fault)}});
  }
  call.done(json_response(200, {{"ghosts", list}, {"max", live::kMaxGhosts}}));
}

void get_sim(const SessionRoutesContext&, const Member& m, RouteCall& call) {
  const live::SessionState s = m.session->state();
  json speed = std::isinf(s.speed) ? json("max") : json(s.speed);
  const live::PastRange past = m.session->past();
  json past_json = past.any ? json{{"first_step", past.first_step}, {"last_step", past.last_step}} : json(nullptr);
  call.done(json_response(200, {{"step", s.step},
                                {"time", s.time},
                                {"paused", s.paused},
                                {"speed", speed},
                                {"faulted", s.faulted},
                                {"past", std::move(past_json)},
                                {"past_bytes", past.bytes}}));
}

void get_events(const SessionRoutesContext&, const Member& m, RouteCall& call) {
  const auto since = static_cast<std::uint64_t>(query_integer(call.request, "since", 0, INT64_MAX / 2, 0));
  const auto limit = static_cast<std::size_t>(query_integer(call.request, "limit", 1, kEventsMaxLimit, 1000));
  const live::EventBatch batch = m.session->events_since(since + 1, limit);
  json events = json::array();
  for (const live::Event& e : batch.events) events.push_back(live::to_json(e));
  call.done(json_response(
      200, {{"events", events}, {"missed", batch.missed}, {"next_seq", batch.next_seq}, {"reset", batch.reset}}));
}

void post_scenario(const SessionRoutesContext& c, const Member& m, RouteCall& call) {
  if (call.request.body.empty())
    throw ApiError(400, "invalid_field", "needs a scenario file's JSON as the body", "body");
  submit(c, m, call, live::LoadScenario{m.session->prepare_scenario(call.body)});
}

void get_demos(const SessionRoutesContext& c, const Member&, RouteCall& call) {
  call.done(json_response(200, c.demos ? c.demos->list_json() : classroom::DemoLibrary().list_json()));
}

void get_demo(const SessionRoutesContext& c, const Member&, RouteCall& call) {
  const std::string& name = call.params.back();
  const classroom::Demo* demo = c.demos ? c.demos->find(name) : nullptr;
  if (!demo)
    throw ApiError(404, "not_found", "no demo called \"" + name + "\" (GET /api/v1/demos lists them)", "path.name");
  call.done(json_response(200, demo->scenario));
}

void get_healthz(const SessionRoutesContext& c, const Member& m, RouteCall& call) {
  const live::SessionState s = m.session->state();
  const double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.started).count();
  const bool failing = c.store && c.store->failing();  // 503 while what the class does is not being kept
  call.done(json_response(failing ? 503 : 200, {{"status", failing ? "degraded" : "ok"},
                                                {"session", m.session->id()},
                                                {"step", s.step},
                                                {"uptime_s", uptime},
                                                {"store", !c.store  ? "none"
                                                          : failing ? "failing"
                                                                    : "ok"}}));
}

void get_metrics(const SessionRoutesContext& c, const Member& m, RouteCall& call) {
  HttpResponse r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = session_metrics_text(*m.session, c.recorder, c.metrics, c.classroom.code_figures(), c.store);
  call.done(std::move(r));
}

std::vector<SessionRoute> session_routes() {
  using C = const SessionRoutesContext&;
  return {
      {"GET", "/state", Who::anyone,
       [](C, const Member& m, RouteCall& call) {
         call.done(json_response(200, live::state_json(m.session->state())));
       }},
      {"GET", "/history", Who::anyone,
       [](C, const Member& m, RouteCall& call) {
         call.done(history_response(*m.session, *m.history, call.request.query));
       },
       true},
      {"GET", "/recording.mcap", Who::anyone,
       [](C, const Member& m, RouteCall& call) {
         call.done(recording_response(*m.session, *m.history, recording_request(call.request.query)));
       },
       true},
      {"GET", "/config", Who::anyone,
       [](C, const Member& m, RouteCall& call) { call.done(json_response(200, live::config_json(*m.session))); }},
      {"GET", "/trajectory", Who::anyone,
       [](C, const Member& m, RouteCall& call) { call.done(json_response(200, *m.session->view()->trajectory)); }},
      {"PUT", "/trajectory", Who::writer, op("trajectory")},
      {"GET", "/controller", Who::anyone, get_controller},
      {"PATCH", "/controller", Who::writer, op("controller")},
      {"GET", "/controller/rules", Who::queued, robot_op("get_rules")},
      {"GET", "/controller/snapshot", Who::queued, robot_op("export_snapshot")},
      {"PUT", "/controller/snapshot", Who::writer, op("snapshot")},
      {"GET", "/disturbances", Who::anyone, get_disturbances},
      {"POST", "/disturbances", Who::writer, post_disturbance},
      {"DELETE", "/disturbances", Who::writer, op("clear_disturbances")},
      {"DELETE", "/disturbances/{id}", Who::writer,
       [](C c, const Member& m, RouteCall& call) {
         submit(c, m, call,
                live::parse_command("remove_disturbance", {{"id", path_id(call.params.back())}},
                                    m.session->action_context(), ""));
       }},
      {"POST", "/actions", Who::writer, op("apply")},
      {"GET", "/sim", Who::anyone, get_sim},
      {"PATCH", "/sim", Who::writer, op("speed")},
      {"POST", "/sim/pause", Who::writer, op("pause")},
      {"POST", "/sim/resume", Who::writer, op("resume")},
      {"POST", "/sim/reset", Who::writer, op("reset")},
      {"POST", "/sim/step", Who::writer, op("step")},
      {"GET", "/ghosts", Who::anyone, get_ghosts},
      {"POST", "/ghosts", Who::writer, op("add_ghost")},
      {"DELETE", "/ghosts/{id}", Who::writer,
       [](C c, const Member& m, RouteCall& call) {
         submit(c, m, call,
                live::parse_command("remove_ghost", {{"robot", path_id(call.params.back())}},
                                    m.session->action_context(), ""));
       }},
      {"GET", "/session/scenario", Who::queued,
       [](C c, const Member& m, RouteCall& call) {
         submit(c, m, call, live::ExportScenario{}, [](const live::Reply& reply) { return reply.body; });
       }},
      {"POST", "/session/scenario", Who::writer, post_scenario},
      {"GET", "/demos", Who::anyone, get_demos},
      {"GET", "/demos/{name}", Who::anyone, get_demo},
      {"GET", "/events", Who::anyone, get_events},
      {"GET", "/schema", Who::anyone, document(params_schema_json().dump())},
      {"GET", "/openapi.json", Who::anyone, document(std::string(openapi_document()))},
      {"GET", "/healthz", Who::anyone, get_healthz},
      {"GET", "/metrics", Who::anyone, get_metrics},
  };
}

}  // namespace

json change_body(const live::Reply& r) {
  json body = r.body.is_null() ? json::object() : r.body.is_object() ? r.body : json{{"result", r.body}};
  body["step"] = r.step;
  body["time"] = r.time;
  body["event_seq"] = r.event_seq;
  return body;
}

HttpResponse command_error_response(const live::CommandError& error) {
  return error_response(live::http_status(error.code), std::string(live::to_string(error.code)), error.message,
                        error.field);
}

void add_session_routes(Router& router, const SessionRoutesContext& context) {
  for (const SessionRoute& r : session_routes()) {
    const auto run = r.run;
    router.add(
        {r.method, std::string(kApiPrefix) + r.path, r.who, false,
         [&context, run](RouteCall& call) { run(context, context.classroom.get(classroom::kMainSessionId), call); }, "",
         r.heavy});
    router.add({r.method, std::string(kApiPrefix) + "/sessions/{session}" + r.path, r.who, false,
                [&context, run](RouteCall& call) { run(context, context.classroom.get(call.params.front()), call); },
                "", r.heavy});
  }
}

}  // namespace psplab::net
