#include "server/net/library_routes.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "server/io/json_input.hpp"
#include "server/live/command_json.hpp"
#include "server/net/api_error.hpp"
#include "server/net/api_routes.hpp"
#include "server/net/session_capture.hpp"

namespace psplab::net {

using nlohmann::json;
using store::LibraryKind;

namespace {

constexpr std::string_view kLibraryPath = "/api/v1/library";
constexpr std::string_view kWhat = "changing the library";

/// Splits `path` below kLibraryPath into its segments ("runs", "3", "file").
std::vector<std::string_view> segments(std::string_view path) {
  std::vector<std::string_view> out;
  path.remove_prefix(kLibraryPath.size());
  while (!path.empty()) {
    path.remove_prefix(1);  // the '/'
    const std::string_view segment = path.substr(0, path.find('/'));
    out.push_back(segment);
    path.remove_prefix(segment.size());
  }
  return out;
}

json item_json(const store::LibraryItem& item, LibraryKind kind) {
  json j = {{"id", item.id},     {"kind", store::library_kind_name(kind)},
            {"name", item.name}, {"created", item.created},
            {"size", item.size}, {"source", item.source}};
  if (kind == LibraryKind::rules) j["run_id"] = item.run_id ? json(*item.run_id) : json(nullptr);
  return j;
}

json list_json(store::Store& s, LibraryKind kind) {
  json entries = json::array();
  for (const store::LibraryItem& item : s.library(kind)) entries.push_back(item_json(item, kind));
  return entries;
}

/// The request body as a JSON object, or 400 naming `body`.
json object_body(const HttpRequest& request) {
  if (request.body.empty()) return json::object();
  if (nests_deeper_than(request.body, kMaxJsonDepth))
    throw ApiError(400, "invalid_json",
                   "the request body nests deeper than " + std::to_string(kMaxJsonDepth) + " levels", "body");
  json body = json::parse(request.body, nullptr, false);
  if (body.is_discarded()) throw ApiError(400, "invalid_json", "the request body is not valid JSON", "body");
  if (!body.is_object()) throw ApiError(400, "invalid_field", "must be a JSON object", "body");
  return body;
}

/// Refuses a member of `body` that is not in `allowed`.
void allow_members(const json& body, std::initializer_list<std::string_view> allowed) {
  std::string names;
  for (std::string_view a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
  for (const auto& [key, value] : body.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw ApiError(400, "invalid_field", "unknown member (allowed: " + names + ")", key);
}

/// The entry's name of `body`.
std::string entry_name(const json& body) {
  const auto it = body.find("name");
  return library_entry_name(it == body.end() ? json() : *it, "name");
}

/// The id of a live session named by `member` of `body` ("main" when absent).
std::string session_member(const json& body, std::string_view member) {
  const auto it = body.find(member);
  if (it == body.end()) return std::string(kMainSessionId);
  if (!it->is_string() || it->get<std::string>().empty())
    throw ApiError(400, "invalid_field", "must be a session id (GET /api/v1/sessions)", std::string(member));
  return it->get<std::string>();
}

/// Adds an entry of `kind` called `name` through `add` once the name is free and the kind has room;
/// returns its item. Runs on the writer's thread.
json add_entry(store::Store& s, LibraryKind kind, const std::string& name,
               const std::function<std::int64_t(store::Store&)>& add) {
  const std::string kind_name(store::library_kind_name(kind));
  if (s.library_find(kind, name))
    throw ApiError(409, "conflict",
                   "the library has " + kind_name + " called '" + name + "' already: pick another name", "name");
  if (s.library(kind).size() >= kMaxLibraryEntries)
    throw ApiError(
        409, "conflict",
        "the library holds at most " + std::to_string(kMaxLibraryEntries) + " " + kind_name + "; delete one first",
        kind_name);
  const std::int64_t id = add(s);
  return item_json(*s.library_item(kind, id), kind);
}

/// 404 naming path.id: no entry `id` of `kind_name`.
ApiError missing_entry(const std::string& kind_name, std::int64_t id) {
  return ApiError(404, "not_found", "the library has no " + kind_name + " entry " + std::to_string(id), "path.id");
}

/// 413 naming `field` when `bytes` exceed kMaxLibraryEntryBytes.
void check_size(std::size_t bytes, const std::string& field) {
  if (bytes > kMaxLibraryEntryBytes)
    throw ApiError(413, "too_large",
                   "this entry's JSON is " + std::to_string(bytes) + " bytes, more than the " +
                       std::to_string(kMaxLibraryEntryBytes) + " an entry may hold",
                   field);
}

/// A download's file name: the entry's name in [A-Za-z0-9._-] (others as '-') and `suffix`.
std::string file_name(const std::string& name, std::string_view suffix) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '-';
  return (out.empty() ? std::string("entry") : out) + std::string(suffix);
}

/// Runs `f` and hands its response, or the error it threw, to `done` (on a thread that has no catch).
void answer(const LibraryRoutes::Done& done, const std::function<HttpResponse()>& f) {
  try {
    done(f());
  } catch (...) {
    done(current_error_response());
  }
}

}  // namespace

std::string library_entry_name(const json& value, const std::string& field) {
  const auto characters = [](const std::string& s) {  // UTF-8 code points: bytes that start one
    return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  };
  if (!value.is_string() || value.get<std::string>().empty() || characters(value.get<std::string>()) > kMaxLibraryName)
    throw InputError(field, "must be a string of 1 to " + std::to_string(kMaxLibraryName) + " characters");
  std::string name = value.get<std::string>();
  if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw InputError(field, "must not hold control characters");
  return name;
}

struct LibraryRoutes::Target {
  std::optional<LibraryKind> kind;  ///< none: /api/v1/library itself
  std::string kind_name;
  std::optional<std::int64_t> id;  ///< /{kind}/{id}…
  std::string tail;                ///< "", "file" or "load"
  std::string allow;               ///< its methods
};

namespace {

/// The target of `path`, or 404.
LibraryRoutes::Target target(std::string_view path, bool parse_id) {
  const std::vector<std::string_view> parts = segments(path);
  LibraryRoutes::Target t;
  t.allow = "GET, HEAD";
  if (parts.empty()) return t;
  t.kind = store::library_kind(parts[0]);
  if (!t.kind || parts.size() > 3 || (parts.size() == 3 && parts[2] != "file" && parts[2] != "load"))
    throw ApiError(
        404, "not_found",
        "no such endpoint: " + std::string(path) + " (/api/v1/library/{runs|rules|sessions}[/{id}[/file|/load]])",
        "path");
  t.kind_name = std::string(parts[0]);
  if (parts.size() == 1) {
    t.allow = "GET, HEAD, POST";
    return t;
  }
  if (parse_id) t.id = parse_integer_argument(parts[1], "path.id", 1, INT64_MAX);
  t.tail = parts.size() == 3 ? std::string(parts[2]) : "";
  t.allow = t.tail == "load" ? "POST" : t.tail == "file" ? "GET, HEAD" : "GET, HEAD, PATCH, DELETE";
  return t;
}

}  // namespace

bool LibraryRoutes::owns(std::string_view path) {
  return path == kLibraryPath || path.starts_with(std::string(kLibraryPath) + "/");
}

std::string LibraryRoutes::allowed_methods(std::string_view path) {
  try {
    return target(path, false).allow;
  } catch (const ApiError&) {
    return "";
  }
}

void LibraryRoutes::handle(const HttpRequest& request, Done done) {
  try {
    const bool head = request.method == "HEAD";
    const std::string method = head ? "GET" : request.method;
    Target t = target(request.path, false);
    std::vector<std::string> methods;
    for (std::string_view rest = t.allow; !rest.empty();) {
      const std::string_view m = rest.substr(0, rest.find(','));
      methods.emplace_back(m);
      rest.remove_prefix(std::min(rest.size(), m.size() + 2));
    }
    if (std::find(methods.begin(), methods.end(), method) == methods.end()) {
      HttpResponse r = error_response(405, "method_not_allowed",
                                      request.method + " is not allowed here (allowed: " + t.allow + ")", "method");
      r.headers.emplace_back("Allow", t.allow);
      return done(std::move(r));
    }
    t = target(request.path, true);
    if (head) {
      done = [inner = std::move(done)](HttpResponse r) {
        r.head_only = true;
        inner(std::move(r));
      };
    }
    if (method == "GET") return get(t, request, done);
    if (t.tail == "load") return load(t, request, done);
    if (auto refusal = context_.directory.check_teacher(request, kWhat)) return done(std::move(*refusal));
    if (method == "POST") return post(t, request, done);
    if (method == "PATCH") return patch(t, request, done);
    remove(t, request, done);
  } catch (...) {
    done(current_error_response());
  }
}

void LibraryRoutes::get(const Target& t, const HttpRequest&, Done& done) {
  if (!t.kind) {
    json all = context_.writer.call([](store::Store& s) {
      json j = json::object();
      for (LibraryKind k : {LibraryKind::run, LibraryKind::rules, LibraryKind::session})
        j[std::string(store::library_kind_name(k))] = list_json(s, k);
      return j;
    });
    all["limits"] = {
        {"entries", kMaxLibraryEntries}, {"name", kMaxLibraryName}, {"entry_bytes", kMaxLibraryEntryBytes}};
    return done(json_response(200, all));
  }
  const LibraryKind kind = *t.kind;
  if (!t.id) {
    json list = context_.writer.call([kind](store::Store& s) { return list_json(s, kind); });
    return done(json_response(200, {{"kind", t.kind_name}, {"entries", std::move(list)}, {"max", kMaxLibraryEntries}}));
  }
  const std::int64_t id = *t.id;
  const bool file = t.tail == "file";
  // {item…, the entry's JSON} (for /file without a session's checkpoint); null when there is no such entry
  json found = context_.writer.call([kind, id, file](store::Store& s) -> json {
    const auto item = s.library_item(kind, id);
    if (!item) return nullptr;
    json j = item_json(*item, kind);
    if (kind == LibraryKind::run) {
      const store::SavedRun run = *s.run(id);
      j["scenario"] = json::parse(run.scenario);
      j["summary"] = json::parse(run.summary);
    } else if (kind == LibraryKind::rules) {
      j["rules"] = json::parse(s.rules(id)->rules);
    } else {
      const store::SavedSession saved = *s.saved_session(id);
      j["step"] = saved.step;
      j["time"] = saved.time;
      if (!file) j["checkpoint"] = json::parse(saved.checkpoint);
      j["export"] = json::parse(saved.export_scenario);
    }
    return j;
  });
  if (found.is_null()) throw missing_entry(t.kind_name, id);
  if (!file) return done(json_response(200, found));
  // the file: a run's scenario, a rule set's rules.json, a saved session's export (a scenario file)
  const char* part = kind == LibraryKind::run ? "scenario" : kind == LibraryKind::rules ? "rules" : "export";
  HttpResponse r = json_response(200, found[part]);
  const std::string suffix = kind == LibraryKind::rules ? ".rules.json" : ".scenario.json";
  r.headers.emplace_back("Content-Disposition",
                         "attachment; filename=\"" + file_name(found["name"].get<std::string>(), suffix) + "\"");
  done(std::move(r));
}

void LibraryRoutes::post(const Target& t, const HttpRequest& request, Done& done) {
  const json body = object_body(request);
  const LibraryKind kind = *t.kind;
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
    throw ApiError(400, "invalid_field", "give " + std::string(upload) + " (an upload) or session, not both",
                   body.contains("session") ? "session" : "robot");
  if (!uploaded) return save_from_session(t, request, name, body, done);
  const json& content = body.at(std::string(upload));
  if (kind == LibraryKind::run) {
    if (!content.is_object()) throw ApiError(400, "invalid_field", "must be a scenario file's object", "scenario");
    try {
      context_.main.prepare_scenario(content);  // exactly what POST /session/scenario checks
    } catch (const InputError& e) {
      throw ApiError(400, "invalid_field", e.message(), e.field().empty() ? "scenario" : "scenario." + e.field());
    }
  } else {
    live::parse_command("snapshot", {{"rules", content}}, context_.main.action_context(), "");  // as PUT /snapshot
  }
  const std::string text = content.dump();
  json item = context_.writer.call([&](store::Store& s) {
    return add_entry(s, kind, name, [&](store::Store& st) {
      return kind == LibraryKind::run ? st.add_run({name, "upload", text, "{}"})
                                      : st.add_rules({name, "upload", text, std::nullopt});
    });
  });
  if (context_.log) context_.log("library: " + t.kind_name + " " + item["id"].dump() + " '" + name + "' uploaded");
  done(json_response(201, item));
}

void LibraryRoutes::save_from_session(const Target& t, const HttpRequest& request, const std::string& name,
                                      const json& body, Done& done) {
  const std::string id = session_member(body, "session");
  const LibraryKind kind = *t.kind;
  store::StoreWriter& writer = context_.writer;
  auto log = context_.log;
  auto saved = [name, log, kind_name = t.kind_name](const json& item, const std::string& from) {
    if (log) log("library: " + kind_name + " " + item["id"].dump() + " '" + name + "' saved from " + from);
  };
  if (kind == LibraryKind::session) {
    const SessionDirectory::SessionTarget target = context_.directory.find(id);
    if (!target.session) throw ApiError(404, "not_found", "no session with id '" + id + "'", "session");
    // the handlers hold no reference to the session (as the keeper's): one removed meanwhile refuses
    capture_session(*target.session, [&writer, done, name, id, saved](std::shared_ptr<SessionCapture> capture,
                                                                      const std::string& why_not) {
      if (!capture) return done(error_response(503, "busy", why_not, "session"));
      writer.post([done, name, id, saved, capture](store::Store& s) {
        answer(done, [&] {
          const std::string source = "session " + id + " at step " + std::to_string(capture->state.step);
          store::SavedSession entry{name,
                                    source,
                                    capture->state.step,
                                    capture->state.time,
                                    capture->checkpoint().dump(),
                                    capture->export_scenario.dump()};
          check_size(entry.checkpoint.size() + entry.export_scenario.size(), "session");
          json item =
              add_entry(s, LibraryKind::session, name, [&](store::Store& st) { return st.add_saved_session(entry); });
          saved(item, source);
          return json_response(201, item);
        });
      });
    });
    return;
  }
  const std::string prefix = std::string(kApiPrefix) + "/sessions/" + id;
  if (kind == LibraryKind::rules) {
    json query = body.contains("robot") ? body["robot"] : json();
    if (!query.is_null() && !query.is_number_unsigned())
      throw ApiError(400, "invalid_field", "must be a robot id (0: the main robot, 1…3: a ghost)", "robot");
    const std::string robot = query.is_null() ? "0" : query.dump();
    HttpRequest snapshot = request;
    snapshot.method = "GET";
    snapshot.path = prefix + "/controller/snapshot";
    snapshot.query = {{"robot", robot}};
    snapshot.body.clear();
    context_.directory.handle(snapshot, [&writer, done, name, id, robot, saved](HttpResponse r) {
      if (r.status != 200) return done(std::move(r));
      writer.post([done, name, id, robot, saved, text = std::move(r.body)](store::Store& s) {
        answer(done, [&] {
          const std::string source = "session " + id + (robot == "0" ? "" : " robot " + robot);
          json item = add_entry(s, LibraryKind::rules, name, [&](store::Store& st) {
            return st.add_rules({name, source, text, std::nullopt});
          });
          saved(item, source);
          return json_response(201, item);
        });
      });
    });
    return;
  }
  // a run: the session's figures now (its entry in GET /api/v1/sessions) and its scenario export
  HttpRequest describe = request;
  describe.method = "GET";
  describe.path = prefix;
  describe.query.clear();
  describe.body.clear();
  SessionDirectory& directory = context_.directory;
  directory.handle(describe, [&directory, request, prefix, &writer, done, name, id, saved](HttpResponse d) {
    if (d.status != 200) return done(std::move(d));
    json summary = json::parse(d.body, nullptr, false);
    summary.erase("clients");
    HttpRequest exported = request;
    exported.method = "GET";
    exported.path = prefix + "/session/scenario";
    exported.query.clear();
    exported.body.clear();
    directory.handle(exported, [&writer, done, name, id, saved, summary](HttpResponse r) {
      if (r.status != 200) return done(std::move(r));
      writer.post([done, name, id, saved, summary, text = std::move(r.body)](store::Store& s) {
        answer(done, [&] {
          const std::string source = "session " + id + " at step " + summary.value("step", json(0)).dump();
          check_size(text.size(), "session");
          json item = add_entry(s, LibraryKind::run, name, [&](store::Store& st) {
            return st.add_run({name, source, text, summary.dump()});
          });
          saved(item, source);
          return json_response(201, item);
        });
      });
    });
  });
}

void LibraryRoutes::patch(const Target& t, const HttpRequest& request, Done& done) {
  const json body = object_body(request);
  allow_members(body, {"name"});
  const std::string name = entry_name(body);
  const LibraryKind kind = *t.kind;
  const std::int64_t id = *t.id;
  json item = context_.writer.call([&](store::Store& s) -> json {
    if (!s.library_item(kind, id)) return nullptr;
    if (const auto other = s.library_find(kind, name); other && *other != id)
      throw ApiError(409, "conflict", "the library has " + t.kind_name + " called '" + name + "' already", "name");
    s.rename_library_item(kind, id, name);
    return item_json(*s.library_item(kind, id), kind);
  });
  if (item.is_null()) throw missing_entry(t.kind_name, id);
  if (context_.log) context_.log("library: " + t.kind_name + " " + std::to_string(id) + " renamed '" + name + "'");
  done(json_response(200, item));
}

void LibraryRoutes::remove(const Target& t, const HttpRequest&, Done& done) {
  const LibraryKind kind = *t.kind;
  const std::int64_t id = *t.id;
  if (!context_.writer.call([kind, id](store::Store& s) { return s.remove_library_item(kind, id); }))
    throw missing_entry(t.kind_name, id);
  if (context_.log) context_.log("library: " + t.kind_name + " " + std::to_string(id) + " deleted");
  done(json_response(200, {{"kind", t.kind_name}, {"id", id}, {"removed", true}}));
}

void LibraryRoutes::load(const Target& t, const HttpRequest& request, Done& done) {
  const json body = object_body(request);
  const LibraryKind kind = *t.kind;
  const std::int64_t id = *t.id;
  if (kind == LibraryKind::session) {  // a new student session from it: the teacher's right, as any new session
    allow_members(body, {"name"});
    const std::string name = entry_name(body);
    return forward(request, "POST", std::string(kApiPrefix) + "/sessions", {{"name", name}, {"from", {{"saved", id}}}},
                   std::move(done));
  }
  const std::string session = session_member(body, "session");
  const std::string prefix = std::string(kApiPrefix) + "/sessions/" + session;
  if (kind == LibraryKind::rules) {
    allow_members(body, {"session", "robot"});
    const auto rules = context_.writer.call([id](store::Store& s) { return s.rules(id); });
    if (!rules) throw missing_entry(t.kind_name, id);
    json put = {{"rules", json::parse(rules->rules)}};
    if (body.contains("robot")) put["robot"] = body["robot"];
    return forward(request, "PUT", prefix + "/controller/snapshot", put, std::move(done));
  }
  allow_members(body, {"session"});
  const auto run = context_.writer.call([id](store::Store& s) { return s.run(id); });
  if (!run) throw missing_entry(t.kind_name, id);
  forward(request, "POST", prefix + "/session/scenario", json::parse(run->scenario), std::move(done));
}

void LibraryRoutes::forward(const HttpRequest& request, std::string method, std::string path, const json& body,
                            Done done) {
  HttpRequest inner = request;
  inner.method = std::move(method);
  inner.path = std::move(path);
  inner.query.clear();
  inner.content_type = "application/json";
  inner.body = body.dump();
  context_.directory.handle(inner, std::move(done));
}

live::RestoredStart LibraryRoutes::restore(std::int64_t id) {
  const auto saved = context_.writer.call([id](store::Store& s) { return s.saved_session(id); });
  if (!saved) throw ApiError(404, "not_found", "the library has no saved session " + std::to_string(id), "from.saved");
  try {
    return live::restore_session(json::parse(saved->checkpoint), context_.model);
  } catch (const FieldError& e) {
    throw ApiError(409, "conflict",
                   "saved session " + std::to_string(id) + " does not read back on this server: " +
                       (e.field().empty() ? std::string("its checkpoint") : e.field()) + " " + e.reason(),
                   "from.saved");
  } catch (const std::invalid_argument& e) {  // the engine's own checks of a restored robot
    throw ApiError(409, "conflict", "saved session " + std::to_string(id) + " does not fit this server: " + e.what(),
                   "from.saved");
  }
}

}  // namespace psplab::net
