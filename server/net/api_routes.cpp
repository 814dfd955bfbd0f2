#include "server/net/api_routes.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "server/io/json_input.hpp"
#include "server/live/command_json.hpp"
#include "server/live/live_json.hpp"
#include "server/live/session_past.hpp"
#include "server/net/api_error.hpp"
#include "server/net/history_window.hpp"
#include "server/net/openapi.hpp"
#include "server/io/params_json.hpp"
#include "server/io/samples_csv.hpp"

namespace psplab::net {
namespace {

using nlohmann::json;

constexpr std::size_t kHistoryDefaultLimit = 10000;  // samples per GET /history unless ?limit=
constexpr std::size_t kEventsMaxLimit = 10000;

/// Who may call a route.
enum class Access {
  read,     ///< anyone, not rate-limited
  command,  ///< anyone, but it runs through the simulation's command queue: rate-limited
  write,    ///< needs the token when one is set; rate-limited
};

/// The next non-empty segment of `path` (consumed from the front), "" when none is left.
std::string_view next_segment(std::string_view& path) {
  while (path.starts_with('/')) path.remove_prefix(1);
  const std::string_view segment = path.substr(0, path.find('/'));
  path.remove_prefix(segment.size());
  return segment;
}

/// Matches `path` against `pattern`, where "{id}" matches one segment (stored in `param`).
/// Allocation-free but for the parameter: it runs for every route of every request.
bool match(std::string_view pattern, std::string_view path, std::string& param) {
  for (;;) {
    const std::string_view p = next_segment(pattern), s = next_segment(path);
    if (p.empty() || s.empty()) return p.empty() && s.empty();
    if (p == "{id}") param = std::string(s);
    else if (p != s) return false;
  }
}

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

/// {"step", "time", "event_seq"} of a change, with the reply's own fields.
json change_body(const live::Reply& r) {
  json body = r.body.is_null() ? json::object() : r.body.is_object() ? r.body : json{{"result", r.body}};
  body["step"] = r.step;
  body["time"] = r.time;
  body["event_seq"] = r.event_seq;
  return body;
}

const live::RobotView* find_robot(const live::SessionView& view, live::RobotId id) {
  for (const live::RobotView& r : view.robots)
    if (r.robot == id) return &r;
  return nullptr;
}

void write_histogram(PrometheusText& out, std::string_view name, std::string_view help,
                     const live::TimingHistogram& h) {
  std::array<double, live::kTimingBucketsNs.size()> upper{};
  for (std::size_t i = 0; i < upper.size(); ++i) upper[i] = static_cast<double>(live::kTimingBucketsNs[i]) * 1e-9;
  out.histogram(name, help, upper, h.counts, h.sum_s);
}

/// The history recorder's figures: every session's, whichever session's /metrics asks.
void write_history_metrics(const live::HistoryRecorder& recorder, PrometheusText& out) {
  std::vector<std::pair<std::string, double>> bytes, missed;
  for (const live::HistoryFigures& f : recorder.figures()) {
    bytes.emplace_back(f.name, static_cast<double>(f.bytes));
    missed.emplace_back(f.name, static_cast<double>(f.missed));
  }
  out.labelled("psplab_history_bytes", "gauge",
               "Bytes of history rows a session holds (its robots' tiers; at most psplab_history_budget_bytes).",
               "session", bytes);
  out.scalar("psplab_history_budget_bytes", "gauge", "Most bytes of history rows one session may hold.",
             static_cast<double>(live::kHistoryBudgetBytes));
  out.labelled("psplab_history_missed_samples_total", "counter",
               "Samples a session's rings overwrote before the history recorder read them (gaps in its history).",
               "session", missed);
  out.scalar("psplab_history_polls_total", "counter", "Passes of the history recorder over every session.",
             static_cast<double>(recorder.polls()));
}

/// ?fields=a,b as names of the sample field table (`kept`: of these only, else of the whole table).
std::vector<std::string> query_fields(const std::string& list_text, std::span<const std::string_view> kept) {
  std::vector<std::string> fields;
  std::string_view list = list_text;
  while (!list.empty()) {
    const std::string_view name = list.substr(0, list.find(','));
    list.remove_prefix(std::min(list.size(), name.size() + 1));
    if (sample_field_index(name) == kSampleFieldCount)
      throw ApiError(400, "invalid_field",
                     "unknown field \"" + std::string(name) + "\" (one of: " + sample_fields_csv_header() + ")",
                     "query.fields");
    if (!kept.empty() && std::find(kept.begin(), kept.end(), name) == kept.end()) {
      std::string names;
      for (std::string_view k : kept) {
        if (!names.empty()) names += ',';
        names += k;
      }
      throw ApiError(400, "invalid_field",
                     "the history does not keep \"" + std::string(name) + "\" (a window has: " + names + ")",
                     "query.fields");
    }
    fields.emplace_back(name);
  }
  return fields;
}

}  // namespace

struct ApiRoutes::Route {
  std::string_view method;
  std::string_view pattern;  ///< below kApiPrefix; "{id}" matches one segment
  Access access;
  std::function<void(ApiRoutes&, Call&)> run;
};

struct ApiRoutes::Call {
  const HttpRequest& request;
  json body;          ///< the parsed body ({} when there is none)
  std::string param;  ///< the {id} segment
  Done done;
};

HttpResponse json_response(int status, const json& body) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

HttpResponse command_error_response(const live::CommandError& error) {
  return error_response(live::http_status(error.code), std::string(live::to_string(error.code)), error.message,
                        error.field);
}

ApiRoutes::ApiRoutes(ApiContext context) : context_(context) {
  const auto op = [](std::string_view name) {
    return [name](ApiRoutes& r, Call& c) { r.command(name, c.body, std::move(c.done)); };
  };
  const auto robot_op = [](std::string_view name) {
    return [name](ApiRoutes& r, Call& c) {
      r.command(name, robot_query_body(c.request), std::move(c.done),
                [](const live::Reply& reply) { return reply.body; });
    };
  };
  const auto document = [](std::string text) {
    auto shared = std::make_shared<const std::string>(std::move(text));
    return [shared](ApiRoutes&, Call& c) {
      HttpResponse r;
      r.body = *shared;
      c.done(std::move(r));
    };
  };
  routes_ = {
      {"GET", "/state", Access::read, &ApiRoutes::get_state},
      {"GET", "/history", Access::read, &ApiRoutes::get_history},
      {"GET", "/config", Access::read, &ApiRoutes::get_config},
      {"GET", "/trajectory", Access::read, &ApiRoutes::get_trajectory},
      {"PUT", "/trajectory", Access::write, op("trajectory")},
      {"GET", "/controller", Access::read, &ApiRoutes::get_controller},
      {"PATCH", "/controller", Access::write, op("controller")},
      {"GET", "/controller/rules", Access::command, robot_op("get_rules")},
      {"GET", "/controller/snapshot", Access::command, robot_op("export_snapshot")},
      {"PUT", "/controller/snapshot", Access::write, op("snapshot")},
      {"GET", "/disturbances", Access::read, &ApiRoutes::get_disturbances},
      {"POST", "/disturbances", Access::write, &ApiRoutes::post_disturbance},
      {"DELETE", "/disturbances", Access::write, op("clear_disturbances")},
      {"DELETE", "/disturbances/{id}", Access::write,
       [](ApiRoutes& r, Call& c) {
         r.command("remove_disturbance", {{"id", path_id(c.param)}}, std::move(c.done));
       }},
      {"POST", "/actions", Access::write, op("apply")},
      {"GET", "/sim", Access::read, &ApiRoutes::get_sim},
      {"PATCH", "/sim", Access::write, op("speed")},
      {"POST", "/sim/pause", Access::write, op("pause")},
      {"POST", "/sim/resume", Access::write, op("resume")},
      {"POST", "/sim/reset", Access::write, op("reset")},
      {"POST", "/sim/step", Access::write, op("step")},
      {"GET", "/ghosts", Access::read, &ApiRoutes::get_ghosts},
      {"POST", "/ghosts", Access::write, op("add_ghost")},
      {"DELETE", "/ghosts/{id}", Access::write,
       [](ApiRoutes& r, Call& c) {
         r.command("remove_ghost", {{"robot", path_id(c.param)}}, std::move(c.done));
       }},
      {"GET", "/session/scenario", Access::command,
       [](ApiRoutes& r, Call& c) {
         r.command("export_scenario", json::object(), std::move(c.done),
                   [](const live::Reply& reply) { return reply.body; });
       }},
      {"POST", "/session/scenario", Access::write, &ApiRoutes::post_scenario},
      {"GET", "/demos", Access::read, &ApiRoutes::get_demos},
      {"GET", "/demos/{id}", Access::read, &ApiRoutes::get_demo},
      {"GET", "/events", Access::read, &ApiRoutes::get_events},
      {"GET", "/schema", Access::read, document(params_schema_json().dump())},
      {"GET", "/openapi.json", Access::read, document(std::string(openapi_document()))},
      {"GET", "/healthz", Access::read, &ApiRoutes::get_healthz},
      {"GET", "/metrics", Access::read, &ApiRoutes::get_metrics},
  };
}

ApiRoutes::~ApiRoutes() = default;

std::string ApiRoutes::allowed_methods(std::string_view path) const {
  std::string allow, param;
  for (const Route& r : routes_)
    if (match(r.pattern, path, param))
      allow += (allow.empty() ? "" : ", ") + std::string(r.method) + (r.method == "GET" ? ", HEAD" : "");
  return allow;
}

void ApiRoutes::handle(const HttpRequest& request, Done done) {
  const std::string_view path = std::string_view(request.path).substr(kApiPrefix.size());
  const bool head = request.method == "HEAD";
  const std::string_view method = head ? std::string_view("GET") : std::string_view(request.method);
  std::string param;
  const Route* found = nullptr;
  for (const Route& r : routes_)
    if (std::string p; r.method == method && match(r.pattern, path, p)) {
      found = &r;
      param = std::move(p);
    }
  if (!found) {
    const std::string allow = allowed_methods(path);
    if (allow.empty()) return done(error_response(404, "not_found", "no such endpoint: " + request.path, "path"));
    HttpResponse r = error_response(405, "method_not_allowed",
                                    request.method + " is not allowed here (allowed: " + allow + ")", "method");
    r.headers.emplace_back("Allow", allow);
    return done(std::move(r));
  }
  if (head) {
    auto inner = std::move(done);
    done = [inner](HttpResponse r) {
      r.head_only = true;
      inner(std::move(r));
    };
  }
  try {
    dispatch(*found, Call{request, json::object(), param, done});
  } catch (...) {
    done(current_error_response());
  }
}

void ApiRoutes::dispatch(const Route& route, Call call) {
  const HttpRequest& request = call.request;
  if (route.access == Access::write) {
    const std::string_view refusal = context_.access.check_header(request.authorization);
    if (refusal == "missing") {
      HttpResponse r = error_response(401, "unauthorized", "writes on this server need 'Authorization: Bearer <token>'",
                                      "authorization");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return call.done(std::move(r));
    }
    if (refusal == "invalid")
      throw ApiError(403, "forbidden", "the bearer token is not valid for this server", "authorization");
  }
  if (route.access != Access::read && !context_.limiter.allow(request.client_key)) {
    std::ostringstream message;
    message << "more than " << context_.limiter.rate() << " commands per second from this client";
    HttpResponse r = error_response(429, "rate_limited", message.str());
    r.headers.emplace_back("Retry-After", "1");
    return call.done(std::move(r));
  }
  if (!request.body.empty()) {  // Site's OriginPolicy made sure it says application/json
    if (nests_deeper_than(request.body, kMaxJsonDepth))
      throw ApiError(400, "invalid_json",
                     "the request body nests deeper than " + std::to_string(kMaxJsonDepth) + " levels", "body");
    call.body = json::parse(request.body, nullptr, false);
    if (call.body.is_discarded()) throw ApiError(400, "invalid_json", "the request body is not valid JSON", "body");
  }
  route.run(*this, call);
}

void ApiRoutes::command(std::string_view op, const json& body, Done done,
                        std::function<json(const live::Reply&)> shape) {
  submit(live::parse_command(op, body, context_.session.action_context(), ""), std::move(done), std::move(shape));
}

void ApiRoutes::submit(live::Command cmd, Done done, std::function<json(const live::Reply&)> shape) {
  auto on_reply = [done, shape = std::move(shape)](const live::Reply& reply) {
    if (!reply.ok) return done(command_error_response(reply.error));
    done(json_response(200, shape ? shape(reply) : change_body(reply)));
  };
  switch (context_.session.submit(std::move(cmd), on_reply)) {
    case live::SubmitStatus::accepted: return;
    case live::SubmitStatus::busy: {
      HttpResponse r = error_response(429, "busy", "the simulation's command queue is full; retry shortly");
      r.headers.emplace_back("Retry-After", "1");
      return done(std::move(r));
    }
    case live::SubmitStatus::stopped: return done(error_response(503, "stopped", "the simulation is not running"));
  }
}

void ApiRoutes::get_state(Call& call) { call.done(json_response(200, live::state_json(context_.session.state()))); }

void ApiRoutes::get_history(Call& call) {
  const HttpRequest& r = call.request;
  const auto robot = static_cast<live::RobotId>(query_integer(r, "robot", 0, 1'000'000'000, live::kMainRobot));
  const live::SessionState state = context_.session.state();
  if (std::none_of(state.robots.begin(), state.robots.end(),
                   [&](const live::RobotStatus& s) { return s.robot == robot; }))
    throw ApiError(404, "not_found", "no robot " + std::to_string(robot), "query.robot");
  const auto limit = static_cast<std::size_t>(query_integer(r, "limit", 1, kMaxHistoryLimit, kHistoryDefaultLimit));
  const std::int64_t decimation = query_integer(r, "decimation", 1, 100000, 1);
  const std::string format = r.query.contains("format") ? r.query.at("format") : "json";
  if (format != "json" && format != "csv")
    throw ApiError(400, "invalid_field", "must be json or csv, got \"" + format + "\"", "query.format");
  const auto fields_it = r.query.find("fields");
  if (const auto window = r.query.find("window"); window != r.query.end()) {
    if (r.query.contains("since"))
      throw ApiError(400, "invalid_field", "give since (the ring's samples from a step) or window, not both",
                     "query.since");
    if (format == "csv")
      throw ApiError(400, "invalid_field", "a window's reply is JSON only: its parts name their decimation",
                     "query.format");
    HistoryWindowRequest w;
    w.robot = robot;
    w.window = parse_number_argument(window->second, "query.window", kMinHistoryWindow, kMaxHistoryWindow);
    w.decimation = decimation;
    w.limit = limit;
    if (r.query.contains("until")) w.until = query_integer(r, "until", 0, INT64_MAX / 2, 0);
    if (fields_it != r.query.end()) w.fields = query_fields(fields_it->second, live::kHistoryFields);
    const json body = history_window(context_.session, context_.history, w);
    HttpResponse response = json_response(200, body);
    response.headers = {{"X-Next-Step", std::to_string(body.at("next_step").get<std::int64_t>())}};
    return call.done(std::move(response));
  }
  if (r.query.contains("until"))
    throw ApiError(400, "invalid_field", "until ends a window: give window=S too", "query.until");
  const std::int64_t since = query_integer(r, "since", 0, INT64_MAX / 2, 0);
  std::vector<std::string> fields;
  if (fields_it != r.query.end()) {
    if (format == "csv")
      throw ApiError(400, "invalid_field", "fields selects JSON members; CSV has every column", "query.fields");
    fields = query_fields(fields_it->second, {});
  }

  std::vector<live::StampedSample> samples;
  const live::RingRead read =
      context_.session.copy_since(robot, since, samples, limit * static_cast<std::size_t>(decimation));
  std::erase_if(samples, [&](const live::StampedSample& s) { return s.sample.step % decimation != 0; });
  HttpResponse response;
  response.headers = {{"X-Next-Step", std::to_string(read.next_step)}, {"X-Missed", std::to_string(read.missed)}};
  if (format == "csv") {
    std::ostringstream csv;
    write_samples_csv_header(csv);
    for (const live::StampedSample& s : samples) write_samples_csv_row(csv, s);
    response.content_type = "text/csv; charset=utf-8";
    response.body = csv.str();
    return call.done(std::move(response));
  }
  json rows = json::array();
  for (const live::StampedSample& s : samples)
    rows.push_back(fields.empty() ? live::sample_json(s) : live::sample_json(s, fields));
  response.body =
      json{
          {"robot", robot}, {"since", since}, {"next_step", read.next_step}, {"missed", read.missed}, {"samples", rows}}
          .dump();
  call.done(std::move(response));
}

void ApiRoutes::get_config(Call& call) { call.done(json_response(200, live::config_json(context_.session))); }

void ApiRoutes::get_trajectory(Call& call) { call.done(json_response(200, *context_.session.view()->trajectory)); }

void ApiRoutes::get_controller(Call& call) {
  const auto robot =
      static_cast<live::RobotId>(query_integer(call.request, "robot", 0, 1'000'000'000, live::kMainRobot));
  const auto view = context_.session.view();
  const live::RobotView* r = find_robot(*view, robot);
  if (!r) throw ApiError(404, "not_found", "no robot " + std::to_string(robot), "query.robot");
  json body = live::controller_json(r->controller);
  body["robot"] = robot;
  call.done(json_response(200, body));
}

void ApiRoutes::get_disturbances(Call& call) {
  const double now = context_.session.state().time;
  json list = json::array();
  for (const live::DisturbanceView& d : *context_.session.view()->disturbances)
    list.push_back(live::disturbance_json(d, now));
  call.done(json_response(200, {{"disturbances", list}}));
}

void ApiRoutes::post_disturbance(Call& call) {
  command("disturbance", call.body, std::move(call.done), [](const live::Reply& reply) {
    json body = change_body(reply);
    if (const auto ids = reply.body.find("disturbance_ids");
        ids != reply.body.end() && ids->is_array() && !ids->empty())
      body["id"] = ids->front();
    return body;
  });
}

void ApiRoutes::get_ghosts(Call& call) {
  json list = json::array();
  for (const live::RobotView& r : context_.session.view()->robots) {
    if (r.robot == live::kMainRobot) continue;
    list.push_back({{"robot", r.robot},
                    {"controller", live::controller_json(r.controller)},
                    {"fault", r.fault.empty() ? json(nullptr) : json(r.fault)}});
  }
  call.done(json_response(200, {{"ghosts", list}, {"max", live::kMaxGhosts}}));
}

void ApiRoutes::get_sim(Call& call) {
  const live::SessionState s = context_.session.state();
  json speed = std::isinf(s.speed) ? json("max") : json(s.speed);
  const live::PastRange past = context_.session.past();
  json past_json = past.any ? json{{"first_step", past.first_step}, {"last_step", past.last_step}} : json(nullptr);
  call.done(json_response(200, {{"step", s.step},
                                {"time", s.time},
                                {"paused", s.paused},
                                {"speed", speed},
                                {"faulted", s.faulted},
                                {"past", std::move(past_json)},
                                {"past_bytes", past.bytes}}));
}

void ApiRoutes::get_events(Call& call) {
  const auto since = static_cast<std::uint64_t>(query_integer(call.request, "since", 0, INT64_MAX / 2, 0));
  const auto limit = static_cast<std::size_t>(query_integer(call.request, "limit", 1, kEventsMaxLimit, 1000));
  const live::EventBatch batch = context_.session.events_since(since + 1, limit);
  json events = json::array();
  for (const live::Event& e : batch.events) events.push_back(live::to_json(e));
  call.done(json_response(
      200, {{"events", events}, {"missed", batch.missed}, {"next_seq", batch.next_seq}, {"reset", batch.reset}}));
}

void ApiRoutes::post_scenario(Call& call) {
  if (call.request.body.empty())
    throw ApiError(400, "invalid_field", "needs a scenario file's JSON as the body", "body");
  submit(live::LoadScenario{context_.session.prepare_scenario(call.body)}, std::move(call.done));
}

void ApiRoutes::get_demos(Call& call) {
  call.done(json_response(200, context_.demos ? context_.demos->list_json() : DemoLibrary().list_json()));
}

void ApiRoutes::get_demo(Call& call) {
  const Demo* demo = context_.demos ? context_.demos->find(call.param) : nullptr;
  if (!demo)
    throw ApiError(404, "not_found", "no demo called \"" + call.param + "\" (GET /api/v1/demos lists them)",
                   "path.name");
  call.done(json_response(200, demo->scenario));
}

void ApiRoutes::get_healthz(Call& call) {
  const live::SessionState s = context_.session.state();
  const double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - context_.started).count();
  call.done(json_response(
      200, {{"status", "ok"}, {"session", context_.session.id()}, {"step", s.step}, {"uptime_s", uptime}}));
}

void ApiRoutes::get_metrics(Call& call) {
  PrometheusText out;
  const live::LoopMetrics m = context_.session.metrics();
  write_histogram(out, "psplab_loop_period_jitter_seconds", "Wake-up minus deadline of real-time steps.", m.jitter);
  write_histogram(out, "psplab_loop_step_compute_seconds",
                  "Wall time of one loop iteration (commands, every robot's step).", m.compute);
  out.scalar("psplab_loop_period_jitter_p50_seconds", "gauge",
             "Median period jitter since the start (1 us resolution).", m.jitter_quantiles.p50_s);
  out.scalar("psplab_loop_period_jitter_p99_seconds", "gauge",
             "99th percentile of the period jitter since the start (1 us resolution).", m.jitter_quantiles.p99_s);
  out.scalar("psplab_loop_period_jitter_p999_seconds", "gauge",
             "99.9th percentile of the period jitter since the start (1 us resolution).", m.jitter_quantiles.p999_s);
  out.scalar("psplab_loop_period_jitter_max_seconds", "gauge", "Largest period jitter since the start.",
             m.jitter.max_s);
  out.scalar("psplab_loop_spin_seconds_total", "counter",
             "Time the simulation thread polled the clock before deadlines (the spin window's CPU cost).", m.spin_s);
  out.scalar("psplab_loop_cpu_seconds_total", "counter", "CPU time of the simulation thread.", m.cpu_s);
  out.scalar("psplab_loop_steps_total", "counter", "Loop iterations that stepped the robots.",
             static_cast<double>(m.steps));
  out.scalar("psplab_loop_overruns_total", "counter", "Real-time steps that finished after the next deadline.",
             static_cast<double>(m.overruns));
  out.scalar("psplab_loop_commands_total", "counter", "Commands the simulation thread applied or answered.",
             static_cast<double>(m.commands));
  out.scalar("psplab_loop_commands_busy_total", "counter", "Commands refused because the queue was full.",
             static_cast<double>(m.refused_busy));
  out.scalar("psplab_loop_events_lost_total", "counter", "Events the simulation thread could not queue.",
             static_cast<double>(m.events_lost));
  out.scalar("psplab_loop_realtime_priority", "gauge", "1 when SCHED_FIFO was granted to the simulation thread.",
             m.realtime_priority ? 1 : 0);
  const live::SessionState s = context_.session.state();
  out.scalar("psplab_sim_step", "gauge", "Steps since the start or the last reset.", static_cast<double>(s.step));
  out.scalar("psplab_sim_paused", "gauge", "1 while paused.", s.paused ? 1 : 0);
  out.scalar("psplab_sim_speed", "gauge", "Real-time factor (+Inf: as fast as possible).", s.speed);
  out.scalar("psplab_sim_robots", "gauge", "Robots stepped: the main one and the ghosts.",
             static_cast<double>(s.robots.size()));
  write_history_metrics(context_.recorder, out);
  write_net_metrics(context_.metrics, out);
  HttpResponse r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = out.text();
  call.done(std::move(r));
}

}  // namespace psplab::net
