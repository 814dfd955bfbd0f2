#include "server/net/session_directory.hpp"

#include "server/store/token_hash.hpp"

#include <algorithm>
#include <cmath>

#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"
#include "server/live/live_json.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {

using nlohmann::json;

namespace {

constexpr std::string_view kSessionsPath = "/api/v1/sessions";
constexpr std::string_view kChallengePath = "/api/v1/challenge";
constexpr double kMaxChallengeDuration = 300;  // [s] of simulated time: scoring 31 runs takes a few seconds
constexpr double kErrorWindow = 5.0;  // [s] of simulated time behind the tool-error RMS of the list
constexpr std::size_t kPathSamples = 4000;  // the class view's tool path: the last 4 s at 1 kHz …
constexpr std::size_t kPathPoints = 40;     // … as this many points

/// A student socket's commands ("/api/v1/sim/pause") go to its own session's routes through the site.
class SessionCommands final : public HttpHandler {
 public:
  SessionCommands(HttpHandler*& site, std::string id) : site_(site), id_(std::move(id)) {}
  void handle(HttpRequest request, std::function<void(HttpResponse)> done) override {
    request.path = std::string(kSessionsPath) + "/" + id_ + request.path.substr(kApiPrefix.size());
    site_->handle(std::move(request), std::move(done));
  }

 private:
  HttpHandler*& site_;
  std::string id_;
};

/// 8 hex digits: short enough for a link, unguessable enough beside its token.
std::string session_id() { return generate_token().substr(0, 8); }

/// 405 with the Allow header.
HttpResponse method_not_allowed(const HttpRequest& request, const std::string& allow) {
  HttpResponse r = error_response(405, "method_not_allowed",
                                  request.method + " is not allowed here (allowed: " + allow + ")", "method");
  r.headers.emplace_back("Allow", allow);
  return r;
}

json parse_body(const HttpRequest& request) {
  if (request.body.empty()) return json::object();
  if (nests_deeper_than(request.body, kMaxJsonDepth))
    throw ApiError(400, "invalid_json", "the request body nests deeper than " + std::to_string(kMaxJsonDepth) +
                                            " levels", "body");
  json body = json::parse(request.body, nullptr, false);
  if (body.is_discarded()) throw ApiError(400, "invalid_json", "the request body is not valid JSON", "body");
  if (!body.is_object()) throw ApiError(400, "invalid_field", "must be an object {\"name\", \"from\"?}", "body");
  return body;
}

}  // namespace

struct SessionDirectory::Entry {
  std::string id, name, token_hash;  ///< the token itself is only in the reply that created the session
  std::uint64_t serial = 0;  ///< order of creation: the list's order
  AccessPolicy access;
  std::unique_ptr<live::LiveSession> session;
  live::HistoryRecorder::Registration history;  ///< ends (waiting for a poll of it) before the session is freed
  std::unique_ptr<ApiRoutes> api;
  std::unique_ptr<SessionCommands> commands;
  std::unique_ptr<StreamHub> hub;
  Entry(std::string i, std::string n, const AccessPolicy& server, std::string hash)
      : id(std::move(i)), name(std::move(n)), token_hash(std::move(hash)), access(server, token_hash) {}
  ~Entry() {
    if (session) session->stop();  // before the hub its event handler publishes to
  }
};

SessionDirectory::SessionDirectory(DirectoryContext context) : context_(std::move(context)) {}

SessionDirectory::~SessionDirectory() {
  // Stopped first: a reply handler still running on a session's worker may hold the last reference
  // to its entry otherwise, and an entry must not be freed on its own session's thread.
  for (const auto& [id, e] : entries_) e->session->stop();
}

bool SessionDirectory::owns(std::string_view path) {
  return path == kSessionsPath || path.starts_with(std::string(kSessionsPath) + "/") || path == kChallengePath;
}

std::string SessionDirectory::allowed_methods(std::string_view path, const ApiRoutes& api) {
  if (path == kChallengePath) return "GET, HEAD, POST";
  const std::string_view rest = path.substr(kSessionsPath.size());
  if (rest.empty() || rest == "/") return "GET, HEAD, POST, PATCH";
  const std::string_view tail = rest.substr(1);
  const std::size_t slash = tail.find('/');
  if (slash == std::string_view::npos) return "GET, HEAD, DELETE";
  return api.allowed_methods(tail.substr(slash));
}

void SessionDirectory::lock_gains(bool locked) {
  const std::lock_guard lock(mutex_);
  gains_locked_ = locked;
}

bool SessionDirectory::locked() const {
  const std::lock_guard lock(mutex_);
  return gains_locked_;
}

std::string SessionDirectory::class_message() const {
  return json{{"type", "class"}, {"gains_locked", locked()}, {"sessions", list(true)}}.dump();
}

std::size_t SessionDirectory::size() const {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

void SessionDirectory::handle(const HttpRequest& request, Done done) {
  collect();
  try {
    if (request.path == kChallengePath) return challenge(request, done);
    const std::string_view rest = std::string_view(request.path).substr(kSessionsPath.size());
    const bool read = request.method == "GET" || request.method == "HEAD";
    if (rest.empty() || rest == "/") {
      if (read) return done(json_response(200, {{"sessions", list()}, {"gains_locked", locked()}}));
      if (request.method == "PATCH") {
        if (auto refusal = check_rights(request, "", true)) return done(std::move(*refusal));
        const json body = parse_body(request);
        for (const auto& [key, value] : body.items())
          if (key != "gains_locked")
            throw ApiError(400, "invalid_field", "unknown member (allowed: gains_locked)", key);
        const auto lock_it = body.find("gains_locked");
        if (lock_it == body.end() || !lock_it->is_boolean())
          throw ApiError(400, "invalid_field", "must be true or false", "gains_locked");
        {
          const std::lock_guard lock(mutex_);
          gains_locked_ = lock_it->get<bool>();
        }
        if (context_.log) context_.log(std::string("students' gains ") + (locked() ? "locked" : "unlocked"));
        return done(json_response(200, {{"gains_locked", locked()}}));
      }
      if (request.method != "POST") return done(method_not_allowed(request, "GET, HEAD, POST, PATCH"));
      json body = parse_body(request);
      if (const auto code = body.find("class"); code != body.end()) {  // a student joins with the class link
        if (!code->is_string() || !constant_time_equal(code->get<std::string>(), context_.class_code))
          throw ApiError(403, "forbidden", "not this class's code (the class link gives it)", "class");
        if (body.contains("from"))
          throw ApiError(400, "invalid_field", "a student's session starts from the teacher's", "from");
        body.erase("class");
      } else if (!branches_own_session(request, body)) {
        if (auto refusal = check_rights(request, "", true)) return done(std::move(*refusal));
      }
      return create(body, done);
    }
    const std::string_view tail = rest.substr(1);
    const std::string id(tail.substr(0, tail.find('/')));
    const std::string_view inner = tail.size() > id.size() ? tail.substr(id.size()) : std::string_view{};
    if (inner.empty()) {
      if (request.method == "DELETE") {
        if (auto refusal = check_rights(request, id, true)) return done(std::move(*refusal));
        return remove(id, std::move(done));
      }
      if (!read) return done(method_not_allowed(request, "GET, HEAD, DELETE"));
      if (id == kMainSessionId)
        return done(json_response(200, describe(id, context_.main, context_.main_hub, "teacher")));
      const std::lock_guard lock(mutex_);
      const auto it = entries_.find(id);
      if (it == entries_.end()) throw ApiError(404, "not_found", "no session with id '" + id + "'", "session");
      return done(json_response(200, describe(id, *it->second->session, *it->second->hub, it->second->name)));
    }
    if (!read)
      if (auto refusal = check_rights(request, id, false, inner)) return done(std::move(*refusal));
    HttpRequest forwarded = request;
    forwarded.path = std::string(kApiPrefix) + std::string(inner);
    if (id == kMainSessionId) return context_.main_api.handle(forwarded, std::move(done));
    std::shared_ptr<Entry> entry;
    {
      const std::lock_guard lock(mutex_);
      const auto it = entries_.find(id);
      if (it == entries_.end()) throw ApiError(404, "not_found", "no session with id '" + id + "'", "session");
      entry = it->second;
    }
    // the entry lives until the reply is out, even if it is removed meanwhile
    entry->api->handle(forwarded, [entry, done = std::move(done)](HttpResponse r) { done(std::move(r)); });
  } catch (...) {
    done(current_error_response());
  }
}

std::optional<HttpResponse> SessionDirectory::check_rights(const HttpRequest& request, const std::string& target,
                                                           bool teacher_only, std::string_view inner,
                                                           std::string_view needs) const {
  if (const auto bearer = bearer_token(request.authorization)) {
    const std::lock_guard lock(mutex_);
    if (const auto it = student_hashes_.find(store::token_hash(*bearer)); it != student_hashes_.end()) {
      const std::string& owner = it->second;
      if (teacher_only)
        return error_response(403, "forbidden",
                              "this is the token of the student session '" + owner + "': " + std::string(needs) +
                                  " needs the teacher's (the server's) token",
                              "authorization");
      if (owner != target)
        return error_response(403, "forbidden",
                              "this is the token of the student session '" + owner + "': it writes that session only",
                              "authorization");
      if (gains_locked_ && inner.starts_with("/controller"))
        return error_response(403, "forbidden", "the teacher locked the students' gains for now", "authorization");
      return std::nullopt;
    }
  }
  if (!teacher_only) return std::nullopt;  // the session's own routes check the token
  const std::string_view refusal = context_.access.check_header(request.authorization);
  if (refusal == "missing") {
    HttpResponse r = error_response(401, "unauthorized", "this needs 'Authorization: Bearer <the teacher's token>'",
                                    "authorization");
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  if (refusal == "invalid")
    return error_response(403, "forbidden", "the bearer token is not the teacher's (the server's)", "authorization");
  return std::nullopt;
}

bool SessionDirectory::branches_own_session(const HttpRequest& request, const json& body) const {
  const auto from = body.find("from");
  if (from == body.end() || !from->is_object() || !from->contains("at_step") || !from->contains("session") ||
      !from->at("session").is_string())
    return false;
  const auto bearer = bearer_token(request.authorization);
  if (!bearer) return false;
  const std::lock_guard lock(mutex_);
  const auto it = student_hashes_.find(store::token_hash(*bearer));
  return it != student_hashes_.end() && it->second == from->at("session").get<std::string>();
}

std::optional<HttpResponse> SessionDirectory::check_teacher(const HttpRequest& request, std::string_view what) const {
  return check_rights(request, "", true, {}, what);
}

std::optional<HttpResponse> SessionDirectory::check_main_write(const HttpRequest& request) const {
  if (request.method == "GET" || request.method == "HEAD" || request.method == "OPTIONS") return std::nullopt;
  return check_rights(request, std::string(kMainSessionId), false);
}

void SessionDirectory::create(const json& body, Done& done) {
  for (const auto& [key, value] : body.items())
    if (key != "name" && key != "from")
      throw ApiError(400, "invalid_field", "unknown member (allowed: name, from)", key);
  const auto name_it = body.find("name");
  const auto characters = [](const std::string& s) {  // UTF-8 code points: bytes that start one
    return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  };
  if (name_it == body.end() || !name_it->is_string() || name_it->get<std::string>().empty() ||
      characters(name_it->get<std::string>()) > kMaxSessionName)
    throw ApiError(400, "invalid_field", "must be a string of 1 to " + std::to_string(kMaxSessionName) + " characters",
                   "name");
  std::string name = name_it->get<std::string>();
  if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw ApiError(400, "invalid_field", "must not hold control characters (it goes to the log)", "name");
  json from = body.value("from", json{{"session", kMainSessionId}});
  const bool past = from.is_object() && from.size() == 2 && from.contains("session") && from.contains("at_step");
  const bool one = from.is_object() && from.size() == 1 &&
                   (from.contains("session") || from.contains("scenario") || from.contains("saved"));
  if (!past && !one)
    throw ApiError(400, "invalid_field",
                   "must be {\"session\": ID}, {\"session\": ID, \"at_step\": N}, {\"scenario\": {…}} or "
                   "{\"saved\": ID}",
                   "from");
  std::int64_t at_step = 0;
  if (past) {
    const json& n = from["at_step"];
    if (!n.is_number_integer() || n.get<std::int64_t>() < 0)
      throw ApiError(400, "invalid_field", "must be a step number ≥ 0 of the session's current run", "from.at_step");
    at_step = n.get<std::int64_t>();
  }
  {
    const std::lock_guard lock(mutex_);
    if (entries_.size() + creating_ >= context_.max_sessions)
      throw ApiError(409, "conflict",
                     "at most " + std::to_string(context_.max_sessions) + " student sessions (--max-sessions); "
                     "remove one first",
                     "sessions");
    ++creating_;
  }
  live::LiveConfig config = context_.config;
  try {
    if (from.contains("saved")) return start_from_saved(std::move(name), std::move(config), from["saved"], done);
    if (from.contains("scenario")) {  // held to what the main session may load (robot, period, no files)
      std::shared_ptr<live::ScenarioStart> start;
      try {
        start = context_.main.prepare_scenario(from["scenario"]);
      } catch (const InputError& e) {
        throw ApiError(400, "invalid_field", e.message(),
                       e.field().empty() ? "from.scenario" : "from.scenario." + e.field());
      }
      return start_entry(std::move(name), std::move(config), std::move(start), done);
    }
    if (!from["session"].is_string()) throw ApiError(400, "invalid_field", "must be a session id", "from.session");
    const std::string source_id = from["session"].get<std::string>();
    live::LiveSession* source = source_id == kMainSessionId ? &context_.main : nullptr;
    std::shared_ptr<Entry> keep;
    if (!source) {
      const std::lock_guard lock(mutex_);
      if (const auto it = entries_.find(source_id); it != entries_.end()) {
        keep = it->second;
        source = keep->session.get();
      }
    }
    if (!source) throw ApiError(404, "not_found", "no session with id '" + source_id + "'", "from.session");
    auto into = std::make_shared<live::ScenarioStart>();
    if (past) config.start_paused = true;  // a branch waits at its step for the student's change
    auto on_fork = [this, keep, into, name, config, done](const live::Reply& reply) mutable {
      if (!reply.ok) {
        {
          const std::lock_guard lock(mutex_);
          --creating_;
        }
        live::CommandError error = reply.error;
        if (error.field == "at_step") error.field = "from.at_step";
        return done(command_error_response(error));
      }
      start_entry(std::move(name), std::move(config), into, std::move(done));
    };
    const live::SubmitStatus submitted = past ? source->branch(at_step, into, std::move(on_fork))
                                              : source->submit(live::Fork{into}, std::move(on_fork));
    if (submitted != live::SubmitStatus::accepted)
      throw ApiError(503, "busy", "the session to fork from is busy or stopped; retry shortly", "from.session");
  } catch (...) {
    const std::lock_guard lock(mutex_);
    --creating_;
    throw;
  }
}

void SessionDirectory::start_from_saved(std::string name, live::LiveConfig config, const json& id, Done& done) {
  if (!id.is_number_integer() || id.get<std::int64_t>() < 1)
    throw ApiError(400, "invalid_field", "must be a saved session's id (GET /api/v1/library/sessions)", "from.saved");
  if (!saved_) throw ApiError(404, "not_found", "this server has no library", "from.saved");
  live::RestoredStart restored = saved_(id.get<std::int64_t>());
  config.start_paused = restored.paused;
  config.speed = restored.speed;
  start_entry(std::move(name), std::move(config), std::make_shared<live::ScenarioStart>(std::move(restored.start)),
              std::move(done));
}

std::shared_ptr<SessionDirectory::Entry> SessionDirectory::build_entry(const std::string& id, std::string name,
                                                                       std::string token_hash, live::LiveConfig config,
                                                                       std::shared_ptr<live::ScenarioStart> start) {
  auto entry = std::make_shared<Entry>(id, std::move(name), context_.access, std::move(token_hash));
  entry->session = start ? std::make_unique<live::LiveSession>(std::move(config), std::move(*start))
                         : std::make_unique<live::LiveSession>(std::move(config));
  entry->history = context_.recorder.add(id, *entry->session);
  entry->api = std::make_unique<ApiRoutes>(ApiContext{*entry->session, entry->history.history(), context_.recorder,
                                                      entry->access, context_.limiter, context_.metrics,
                                                      context_.started, nullptr});
  entry->commands = std::make_unique<SessionCommands>(site_, id);
  entry->hub = std::make_unique<StreamHub>(*entry->session, entry->access, context_.origins, *entry->commands,
                                           context_.metrics, context_.log);
  entry->session->set_event_handler([hub = entry->hub.get()](const live::Event& e) { hub->publish(e); });
  entry->session->start();
  return entry;
}

void SessionDirectory::register_entry(const std::shared_ptr<Entry>& entry, std::uint64_t serial) {
  student_hashes_[entry->token_hash] = entry->id;
  entry->serial = serial;
  serial_ = std::max(serial_, serial);
  entries_[entry->id] = entry;
}

void SessionDirectory::start_entry(std::string name, live::LiveConfig config,
                                   std::shared_ptr<live::ScenarioStart> start, Done done) {
  const std::string token = generate_token();
  std::shared_ptr<Entry> entry;
  try {
    entry = build_entry(session_id(), std::move(name), store::token_hash(token), std::move(config), std::move(start));
  } catch (const std::exception& e) {
    {
      const std::lock_guard lock(mutex_);
      --creating_;
    }
    return done(error_response(500, "internal_error", std::string("the session could not start: ") + e.what()));
  }
  {
    const std::lock_guard lock(mutex_);
    --creating_;
    register_entry(entry, serial_ + 1);
  }
  if (context_.log) context_.log("session " + entry->id + " '" + entry->name + "' created");  // never its token
  done(json_response(201, {{"id", entry->id},
                           {"name", entry->name},
                           {"token", token},
                           {"url", "/?session=" + entry->id + "&token=" + token}}));
}

void SessionDirectory::restore(RestoredSession restored) {
  auto entry = build_entry(restored.id, std::move(restored.name), std::move(restored.token_hash),
                           std::move(restored.config), std::move(restored.start));
  {
    const std::lock_guard lock(mutex_);
    register_entry(entry, restored.serial);
  }
  if (context_.log) context_.log("session " + entry->id + " '" + entry->name + "' restored");
}

std::vector<SessionDirectory::Member> SessionDirectory::members() const {
  std::vector<Member> out;
  const std::lock_guard lock(mutex_);
  for (const auto& [id, e] : entries_) out.push_back({id, e->name, e->token_hash, e->serial, e->session.get(), e});
  std::sort(out.begin(), out.end(), [](const Member& a, const Member& b) { return a.serial < b.serial; });
  return out;
}

json SessionDirectory::list(bool with_paths) const {
  json out = json::array();
  out.push_back(describe(std::string(kMainSessionId), context_.main, context_.main_hub, "teacher", with_paths));
  std::vector<std::shared_ptr<Entry>> entries;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [id, e] : entries_) entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a->serial < b->serial; });
  for (const auto& e : entries) out.push_back(describe(e->id, *e->session, *e->hub, e->name, with_paths));
  return out;
}

json SessionDirectory::describe(const std::string& id, live::LiveSession& session, StreamHub& hub,
                                const std::string& name, bool with_path) const {
  const live::SessionState state = session.state();
  const auto view = session.view();
  const double period = view->simulation.control_period;
  std::vector<live::StampedSample> recent;
  session.copy_since(live::kMainRobot, state.step - static_cast<std::int64_t>(kErrorWindow / period), recent);
  double sum_sq = 0;
  for (const live::StampedSample& s : recent) sum_sq += s.sample.tool_error * s.sample.tool_error;
  json rules = nullptr;
  if (!recent.empty()) rules = json::array({recent.back().sample.rules[0], recent.back().sample.rules[1],
                                            recent.back().sample.rules[2]});
  const live::RobotView& main = view->robots.front();
  json path = json::array();
  const std::size_t from = recent.size() > kPathSamples ? recent.size() - kPathSamples : 0;
  for (std::size_t k = from; with_path && k < recent.size(); k += kPathSamples / kPathPoints)
    path.push_back({recent[k].sample.tool_actual.x(), recent[k].sample.tool_actual.y()});
  json entry = {{"id", id},
          {"name", name},
          {"clients", hub.client_count()},
          {"step", state.step},
          {"time", state.time},
          {"paused", state.paused},
          {"tool_error_rms_mm",
           recent.empty() ? json(nullptr) : json(1e3 * std::sqrt(sum_sq / static_cast<double>(recent.size())))},
          {"rules", rules},
          {"controller", live::controller_json(main.controller)},
          {"ghosts", view->robots.size() - 1},
          {"fault", main.fault.empty() ? json(nullptr) : json(main.fault)}};
  if (with_path) entry["path"] = std::move(path);
  return entry;
}

void SessionDirectory::challenge(const HttpRequest& request, Done& done) {
  if (request.method == "GET" || request.method == "HEAD") {
    const auto format = request.query.find("format");
    if (format == request.query.end() || format->second == "json")
      return done(json_response(200, challenge_.results()));
    if (format->second != "csv") throw ApiError(400, "invalid_field", "must be json or csv", "query.format");
    HttpResponse r;
    r.content_type = "text/csv; charset=utf-8";
    r.headers.emplace_back("Content-Disposition", "attachment; filename=\"challenge.csv\"");
    r.body = challenge_.results_csv();
    return done(std::move(r));
  }
  if (request.method != "POST") return done(method_not_allowed(request, "GET, HEAD, POST"));
  if (auto refusal = check_rights(request, "", true)) return done(std::move(*refusal));
  const json body = parse_body(request);
  for (const auto& [key, value] : body.items())
    if (key != "scenario") throw ApiError(400, "invalid_field", "unknown member (allowed: scenario)", key);
  const auto it = body.find("scenario");
  if (it == body.end() || !it->is_object())
    throw ApiError(400, "invalid_field", "must be a scenario object", "scenario");
  const json& challenge = *it;
  const auto duration = challenge.find("duration");
  if (duration == challenge.end() || !duration->is_number() || !(duration->get<double>() > 0) ||
      duration->get<double>() > kMaxChallengeDuration)
    throw ApiError(400, "invalid_field", "must be a number of seconds in (0, " +
                                            json(kMaxChallengeDuration).dump() + "]", "scenario.duration");
  std::vector<Contestant> contestants{
      {std::string(kMainSessionId), "teacher", context_.main.view()->robots[0].controller}};
  std::vector<std::pair<live::LiveSession*, std::shared_ptr<Entry>>> live{{&context_.main, nullptr}};
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [id, e] : entries_) {
      contestants.push_back({id, e->name, e->session->view()->robots[0].controller});
      live.emplace_back(e->session.get(), e);
    }
  }
  std::vector<std::shared_ptr<live::ScenarioStart>> starts;  // all checked before any session changes
  for (std::size_t k = 0; k < contestants.size(); ++k) {
    try {
      const json scenario = contestant_scenario(challenge, contestants[k].controller);
      if (k == 0) parse_scenario(scenario, ".");  // as the scoring will read it
      starts.push_back(live[k].first->prepare_scenario(scenario));
    } catch (const InputError& e) {
      if (k > 0) {  // this student's gains do not fit the challenge: scored as refused, not loaded
        starts.push_back(nullptr);
        continue;
      }
      throw ApiError(400, "invalid_field", e.message(), e.field().empty() ? "scenario" : "scenario." + e.field());
    }
  }
  challenge_.start(challenge, contestants);
  for (std::size_t k = 0; k < live.size(); ++k)  // the students watch their robot run it
    if (starts[k]) live[k].first->submit(live::LoadScenario{starts[k]}, {});
  if (context_.log) context_.log("challenge '" + challenge.value("name", "") + "' started for " +
                                 std::to_string(contestants.size()) + " sessions");
  done(json_response(202, challenge_.results()));
}

void SessionDirectory::remove(const std::string& id, Done done) {
  if (id == kMainSessionId)
    return done(error_response(409, "conflict", "the main session cannot be removed", "session"));
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard lock(mutex_);
    const auto it = entries_.find(id);
    if (it == entries_.end())
      return done(error_response(404, "not_found", "no session with id '" + id + "'", "session"));
    entry = it->second;
    entries_.erase(it);
    student_hashes_.erase(entry->token_hash);
  }
  entry->session->stop();
  entry->hub->close_all(1001, "the session was removed");
  {
    const std::lock_guard lock(mutex_);
    retired_.push_back(entry);
  }
  if (context_.log) context_.log("session " + id + " '" + entry->name + "' removed");
  if (context_.removed) context_.removed(id);
  done(json_response(200, {{"id", id}, {"removed", true}}));
}

void SessionDirectory::collect() {
  std::vector<std::shared_ptr<Entry>> gone;
  {
    const std::lock_guard lock(mutex_);
    std::erase_if(retired_, [&](std::shared_ptr<Entry>& e) {
      if (e.use_count() != 1) return false;
      gone.push_back(std::move(e));
      return true;
    });
  }
}  // `gone` frees them here, outside the lock

SessionDirectory::StreamTarget SessionDirectory::stream(const std::string& id) {
  if (id.empty() || id == kMainSessionId) return {&context_.main_hub, nullptr};
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return {};
  return {it->second->hub.get(), it->second};
}

SessionDirectory::SessionTarget SessionDirectory::find(const std::string& id) {
  if (id == kMainSessionId) return {&context_.main, nullptr};
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return {};
  return {it->second->session.get(), it->second};
}

std::vector<SessionDirectory::StreamTarget> SessionDirectory::hubs() {
  std::vector<StreamTarget> out{{&context_.main_hub, nullptr}};
  const std::lock_guard lock(mutex_);
  for (const auto& [id, e] : entries_) out.push_back({e->hub.get(), e});
  return out;
}

}  // namespace psplab::net
