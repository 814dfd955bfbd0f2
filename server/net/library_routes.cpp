#include "server/net/library_routes.hpp"

#include "server/io/json_input.hpp"
#include "server/net/api_error.hpp"
#include "server/net/class_routes.hpp"
#include "server/net/session_routes.hpp"

namespace psplab::net {

using classroom::Reason;
using classroom::Refused;
using nlohmann::json;
using store::LibraryKind;

namespace {

constexpr std::string_view kWhat = "changing the library";

/// Refuses a member of `body` that is not in `allowed`.
void allow_members(const json& body, std::initializer_list<std::string_view> allowed) {
  std::string names;
  for (std::string_view a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
  for (const auto& [key, value] : body.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw Refused(Reason::invalid, key, "unknown member (allowed: " + names + ")");
}

/// The entry's name of `body`.
std::string entry_name(const json& body) {
  const auto it = body.find("name");
  return classroom::library_entry_name(it == body.end() ? json() : *it, "name");
}

/// The id of a live session named by member `session` of `body` ("main" when absent).
std::string session_member(const json& body) {
  const auto it = body.find("session");
  if (it == body.end()) return std::string(classroom::kMainSessionId);
  if (!it->is_string() || it->get<std::string>().empty())
    throw Refused(Reason::invalid, "session", "must be a session id (GET /api/v1/sessions)");
  return it->get<std::string>();
}

std::int64_t entry_id(const std::string& segment) { return parse_integer_argument(segment, "path.id", 1, INT64_MAX); }

/// A library call's item as a response with `status`, or its refusal's.
auto item_done(const Done& done, int status) {
  return [done, status](const std::variant<json, classroom::Refusal>& result) {
    if (const auto* refusal = std::get_if<classroom::Refusal>(&result)) return done(error_response(*refusal));
    done(json_response(status, std::get<json>(result)));
  };
}

/// POST /library/{kind}: an upload (a scenario, a rules file) or a save from a live session.
void post(classroom::Library& library, LibraryKind kind, RouteCall& call) {
  const json& body = call.body;
  const std::string_view upload = kind == LibraryKind::run ? "scenario" : kind == LibraryKind::rules ? "rules" : "";
  if (kind == LibraryKind::rules)
    allow_members(body, {"name", "session", "robot", "rules"});
  else if (kind == LibraryKind::run)
    allow_members(body, {"name", "session", "scenario"});
  else
    allow_members(body, {"name", "session"});
  const std::string name = entry_name(body);
  const bool uploaded = !upload.empty() && body.contains(upload);
  if (uploaded && (body.contains("session") || body.contains("robot")))
    throw Refused(Reason::invalid, body.contains("session") ? "session" : "robot",
                  "give " + std::string(upload) + " (an upload) or session, not both");
  if (uploaded)
    return call.done(json_response(201, library.upload(call.caller, kind, name, body.at(std::string(upload)))));
  live::RobotId robot = live::kMainRobot;
  if (const auto it = body.find("robot"); it != body.end()) {
    if (!it->is_number_unsigned() || it->get<std::uint64_t>() > 1'000'000'000)
      throw Refused(Reason::invalid, "robot", "must be a robot id (0: the main robot, 1…3: a ghost)");
    robot = it->get<live::RobotId>();
  }
  library.save(call.caller, kind, name, session_member(body), robot, item_done(call.done, 201));
}

/// POST /library/{kind}/{id}/load: a run replayed or a rule set warm-started in a session, or a
/// saved session made into a new one.
void load(classroom::Library& library, LibraryKind kind, RouteCall& call) {
  const std::int64_t id = entry_id(call.params[0]);
  const json& body = call.body;
  if (kind == LibraryKind::session) {  // a new student session from it: the teacher's right, as any new session
    allow_members(body, {"name"});
    return library.load_session(call.caller, id, entry_name(body),
                                [done = call.done](const auto& result) { done(created_response(result)); });
  }
  if (kind == LibraryKind::rules)
    allow_members(body, {"session", "robot"});
  else
    allow_members(body, {"session"});
  library.load(call.caller, kind, id, session_member(body), body.contains("robot") ? body["robot"] : json(),
               [done = call.done](const live::Reply& reply) {
                 if (!reply.ok) return done(command_error_response(reply.error));
                 done(json_response(200, change_body(reply)));
               });
}

}  // namespace

void add_library_routes(Router& router, classroom::Library& library) {
  const std::string root = std::string(kApiPrefix) + "/library";
  classroom::Library* lib = &library;
  // every library route reads or writes the store (and waits for its writer): off the I/O threads
  const auto add = [&router](Route route) {
    route.heavy = true;
    router.add(std::move(route));
  };
  add({"GET", root, Who::anyone, false, [lib](RouteCall& call) { call.done(json_response(200, lib->overview())); }});
  for (LibraryKind kind : {LibraryKind::run, LibraryKind::rules, LibraryKind::session}) {
    const std::string base = root + "/" + std::string(store::library_kind_name(kind));
    add({"GET", base, Who::anyone, false,
         [lib, kind](RouteCall& call) { call.done(json_response(200, lib->list(kind))); }});
    add({"POST", base, Who::teacher, true, [lib, kind](RouteCall& call) { post(*lib, kind, call); },
         std::string(kWhat)});
    add({"GET", base + "/{id}", Who::anyone, false,
         [lib, kind](RouteCall& call) { call.done(json_response(200, lib->entry(kind, entry_id(call.params[0])))); }});
    add({"PATCH", base + "/{id}", Who::teacher, true,
         [lib, kind](RouteCall& call) {
           allow_members(call.body, {"name"});
           call.done(
               json_response(200, lib->rename(call.caller, kind, entry_id(call.params[0]), entry_name(call.body))));
         },
         std::string(kWhat)});
    add({"DELETE", base + "/{id}", Who::teacher, false,
         [lib, kind](RouteCall& call) {
           const std::int64_t id = entry_id(call.params[0]);
           lib->remove(call.caller, kind, id);
           call.done(json_response(200, {{"kind", store::library_kind_name(kind)}, {"id", id}, {"removed", true}}));
         },
         std::string(kWhat)});
    add({"GET", base + "/{id}/file", Who::anyone, false, [lib, kind](RouteCall& call) {
           const classroom::Library::File file = lib->file(kind, entry_id(call.params[0]));
           HttpResponse r = json_response(200, file.content);
           r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + file.file_name + "\"");
           call.done(std::move(r));
         }});
    add({"POST", base + "/{id}/load", Who::writer, true, [lib, kind](RouteCall& call) { load(*lib, kind, call); }});
  }
}

}  // namespace psplab::net
