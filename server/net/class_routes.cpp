#include "server/net/class_routes.hpp"

#include "server/net/api_error.hpp"

namespace psplab::net {

using classroom::Reason;
using classroom::Refused;
using nlohmann::json;

namespace {

/// Refuses a member of `body` that is not in `allowed`.
void allow_members(const json& body, std::string_view allowed) {
  for (const auto& [key, value] : body.items()) {
    bool known = false;
    for (std::string_view rest = allowed; !rest.empty();) {
      const std::string_view name = rest.substr(0, rest.find(','));
      known |= name == key;
      rest.remove_prefix(std::min(rest.size(), name.size() + 2));
    }
    if (!known) throw Refused(Reason::invalid, key, "unknown member (allowed: " + std::string(allowed) + ")");
  }
}

classroom::Origin origin_of(const json& from) {
  const bool past = from.is_object() && from.size() == 2 && from.contains("session") && from.contains("at_step");
  const bool one = from.is_object() && from.size() == 1 &&
                   (from.contains("session") || from.contains("scenario") || from.contains("saved"));
  if (!past && !one)
    throw Refused(Reason::invalid, "from",
                  "must be {\"session\": ID}, {\"session\": ID, \"at_step\": N}, {\"scenario\": {…}} or "
                  "{\"saved\": ID}");
  if (from.contains("saved")) {
    const json& id = from["saved"];
    if (!id.is_number_integer() || id.get<std::int64_t>() < 1)
      throw Refused(Reason::invalid, "from.saved", "must be a saved session's id (GET /api/v1/library/sessions)");
    return classroom::FromSaved{id.get<std::int64_t>()};
  }
  if (from.contains("scenario")) return classroom::FromScenario{from["scenario"]};
  if (!from["session"].is_string()) throw Refused(Reason::invalid, "from.session", "must be a session id");
  const std::string session = from["session"].get<std::string>();
  if (!past) return classroom::FromSession{session};
  const json& n = from["at_step"];
  if (!n.is_number_integer() || n.get<std::int64_t>() < 0)
    throw Refused(Reason::invalid, "from.at_step", "must be a step number ≥ 0 of the session's current run");
  return classroom::FromPast{session, n.get<std::int64_t>()};
}

}  // namespace

std::string client_address(std::string_view client) {
  if (client.starts_with('[')) return std::string(client.substr(1, client.find(']') - 1));
  const std::size_t colon = client.rfind(':');
  if (colon == std::string_view::npos || client.find(':') != colon) return std::string(client);  // bare v4 or v6
  return std::string(client.substr(0, colon));
}

classroom::NewSession new_session_request(const json& body, std::string address) {
  allow_members(body, "name, from, class");
  classroom::NewSession request;
  request.address = std::move(address);
  if (const auto code = body.find("class"); code != body.end()) {
    if (!code->is_string())
      throw Refused(Reason::forbidden, "class", "not this class's code (the class link gives it)");
    if (body.contains("from")) throw Refused(Reason::invalid, "from", "a student's session starts from the teacher's");
    request.class_code = code->get<std::string>();
  }
  const auto name = body.find("name");
  request.name = classroom::session_name(name == body.end() ? json() : *name);
  if (const auto from = body.find("from"); from != body.end()) request.from = origin_of(*from);
  return request;
}

HttpResponse created_response(const std::variant<classroom::Created, classroom::Refusal>& result) {
  if (const auto* refusal = std::get_if<classroom::Refusal>(&result)) return error_response(*refusal);
  const auto& c = std::get<classroom::Created>(result);
  return json_response(
      201, {{"id", c.id}, {"name", c.name}, {"token", c.token}, {"url", "/?session=" + c.id + "&token=" + c.token}});
}

void add_class_routes(Router& router, classroom::Classroom& cls) {
  const std::string sessions = std::string(kApiPrefix) + "/sessions";
  router.add({"GET", sessions, Who::anyone, false, [&cls](RouteCall& call) {
                call.done(json_response(200, {{"sessions", cls.list()}, {"gains_locked", cls.locked()}}));
              }});
  router.add({"POST", sessions, Who::anyone, true, [&cls](RouteCall& call) {
                // the rights depend on the request (a class code, a branch of one's own session)
                cls.create(call.caller, new_session_request(call.body, client_address(call.request.client)),
                           [done = call.done](const auto& result) { done(created_response(result)); });
              }});
  router.add({"PATCH", sessions, Who::teacher, true,
              [&cls](RouteCall& call) {
                allow_members(call.body, "gains_locked");
                const auto lock = call.body.find("gains_locked");
                if (lock == call.body.end() || !lock->is_boolean())
                  throw Refused(Reason::invalid, "gains_locked", "must be true or false");
                cls.lock_gains(call.caller, lock->get<bool>());
                call.done(json_response(200, {{"gains_locked", cls.locked()}}));
              },
              "locking the students' gains"});
  router.add({"GET", sessions + "/{session}", Who::anyone, false,
              [&cls](RouteCall& call) { call.done(json_response(200, cls.describe(cls.get(call.params[0])))); }});
  router.add({"DELETE", sessions + "/{session}", Who::teacher, false, [&cls](RouteCall& call) {
                cls.remove(call.caller, call.params[0]);
                call.done(json_response(200, {{"id", call.params[0]}, {"removed", true}}));
              }});

  const std::string challenge = std::string(kApiPrefix) + "/challenge";
  router.add({"GET", challenge, Who::anyone, false, [&cls](RouteCall& call) {
                const auto format = call.request.query.find("format");
                if (format == call.request.query.end() || format->second == "json")
                  return call.done(json_response(200, cls.challenge().results()));
                if (format->second != "csv") throw Refused(Reason::invalid, "query.format", "must be json or csv");
                HttpResponse r;
                r.content_type = "text/csv; charset=utf-8";
                r.headers.emplace_back("Content-Disposition", "attachment; filename=\"challenge.csv\"");
                r.body = cls.challenge().results_csv();
                call.done(std::move(r));
              }});
  router.add({"POST", challenge, Who::teacher, true,
              [&cls](RouteCall& call) {
                allow_members(call.body, "scenario");
                const auto it = call.body.find("scenario");
                if (it == call.body.end() || !it->is_object())
                  throw Refused(Reason::invalid, "scenario", "must be a scenario object");
                call.done(json_response(202, cls.start_challenge(call.caller, *it)));
              },
              "starting a challenge"});
}

}  // namespace psplab::net
