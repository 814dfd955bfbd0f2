#include "server/net/router.hpp"

#include <memory>
#include <sstream>

#include "server/classroom/access.hpp"
#include "server/io/json_input.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {

using nlohmann::json;

namespace {

/// The next non-empty segment of `path` (consumed from the front), "" when none is left.
std::string_view next_segment(std::string_view& path) {
  while (path.starts_with('/')) path.remove_prefix(1);
  const std::string_view segment = path.substr(0, path.find('/'));
  path.remove_prefix(segment.size());
  return segment;
}

/// Matches `path` against `pattern`, where "{name}" matches one segment (appended to `params`).
bool match(std::string_view pattern, std::string_view path, std::vector<std::string>& params) {
  for (;;) {
    const std::string_view p = next_segment(pattern), s = next_segment(path);
    if (p.empty() || s.empty()) return p.empty() && s.empty();
    if (p.starts_with('{'))
      params.emplace_back(s);
    else if (p != s)
      return false;
  }
}

}  // namespace

std::string normalise_path(std::string_view path) {
  std::vector<std::string_view> kept;
  while (!path.empty()) {
    const std::string_view segment = next_segment(path);
    if (segment.empty() || segment == ".") continue;
    if (segment == "..") {
      if (!kept.empty()) kept.pop_back();
      continue;
    }
    kept.push_back(segment);
  }
  std::string out;
  for (std::string_view s : kept) (out += '/') += s;
  return out.empty() ? "/" : out;
}

json parse_json_body(const std::string& body, bool object) {
  if (body.empty()) return json::object();
  if (nests_deeper_than(body, kMaxJsonDepth))
    throw ApiError(400, "invalid_json",
                   "the request body nests deeper than " + std::to_string(kMaxJsonDepth) + " levels", "body");
  json parsed = json::parse(body, nullptr, false);
  if (parsed.is_discarded()) throw ApiError(400, "invalid_json", "the request body is not valid JSON", "body");
  if (object && !parsed.is_object()) throw ApiError(400, "invalid_field", "must be a JSON object", "body");
  return parsed;
}

std::string Router::allowed(std::string_view path) const {
  std::string allow;
  std::vector<std::string> params;
  for (const Route& r : routes_)
    if (match(r.pattern, path, params)) {
      const std::string methods = r.method + (r.method == "GET" ? ", HEAD" : "");
      if (allow.find(methods) == std::string::npos) allow += (allow.empty() ? "" : ", ") + methods;
    }
  return allow;
}

void Router::handle(const HttpRequest& request, Done done) const {
  const std::string path = normalise_path(request.path);
  const bool head = request.method == "HEAD";
  const std::string_view method = head ? std::string_view("GET") : std::string_view(request.method);
  const Route* found = nullptr;
  std::vector<std::string> params;
  for (const Route& r : routes_) {
    std::vector<std::string> p;
    if (r.method == method && match(r.pattern, path, p)) {
      found = &r;
      params = std::move(p);
      break;
    }
  }
  if (!found) {
    const std::string allow = allowed(path);
    if (allow.empty()) return done(error_response(404, "not_found", "no such endpoint: " + request.path, "path"));
    HttpResponse r = error_response(405, "method_not_allowed",
                                    request.method + " is not allowed here (allowed: " + allow + ")", "method");
    r.headers.emplace_back("Allow", allow);
    return done(std::move(r));
  }
  if (head) {
    done = [inner = std::move(done)](HttpResponse r) {
      r.head_only = true;
      inner(std::move(r));
    };
  }
  if (!found->heavy || !heavy_) return call_route(*found, request, std::move(params), done);
  auto copy = std::make_shared<const HttpRequest>(request);  // the job outlives this call
  const bool queued = heavy_->try_post([this, route = found, copy, params = std::move(params), done]() mutable {
    call_route(*route, *copy, std::move(params), done);
  });
  if (!queued) {
    HttpResponse r = error_response(503, "busy",
                                    "the server is answering " + std::to_string(heavy_->capacity()) +
                                        " expensive requests (history, library uploads and files) already; "
                                        "retry shortly",
                                    "path");
    r.headers.emplace_back("Retry-After", "1");
    done(std::move(r));
  }
}

void Router::call_route(const Route& route, const HttpRequest& request, std::vector<std::string> params,
                        const Done& done) const {
  try {
    const auto bearer = classroom::bearer_token(request.authorization);
    RouteCall call{request, std::move(params), json::object(),
                   classroom_.identify(bearer ? std::optional<std::string_view>(*bearer) : std::nullopt), done};
    dispatch(route, call);
  } catch (...) {
    done(current_error_response());
  }
}

void Router::dispatch(const Route& route, RouteCall& call) const {
  using Kind = classroom::Caller::Kind;
  if (route.who == Who::teacher) classroom_.require(call.caller, classroom::Act::teach, "", route.what);
  // a write without credentials, or with a token the class does not know; the typed call decides the rest
  if (route.who == Who::writer && (call.caller.kind == Kind::anonymous || call.caller.kind == Kind::unknown_token))
    classroom_.require(call.caller, classroom::Act::write, "");
  if (route.who != Who::anyone && !limiter_.allow(call.request.client_key)) {
    std::ostringstream message;
    message << "more than " << limiter_.rate() << " commands per second from this client";
    HttpResponse r = error_response(429, "rate_limited", message.str());
    r.headers.emplace_back("Retry-After", "1");
    return call.done(std::move(r));
  }
  // Site's OriginPolicy made sure a body says application/json
  call.body = parse_json_body(call.request.body, route.object_body);
  route.run(call);
}

}  // namespace psplab::net
