#pragma once
// The HTTP request and response as the Beast-free parts of the server see them (routes, static
// files, access control): plain strings, so they compile fast and are unit-tested without sockets.
// server/net/http_server.cpp converts Beast messages to and from these.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace psplab::net {

/// One HTTP request, after parsing and percent-decoding of the target.
struct HttpRequest {
  std::string method;                         ///< "GET", "POST", … (upper case, as sent)
  std::string path;                           ///< decoded path without the query: "/api/v1/state"
  std::map<std::string, std::string> query;   ///< decoded query parameters (the last one wins)
  std::string authorization;                  ///< the Authorization header, "" if absent
  std::string content_type;                   ///< the Content-Type header, "" if absent
  std::string host;                           ///< the Host header ("name:port"), "" if absent
  std::string origin;                         ///< the Origin header (a browser page's origin), "" if absent
  std::string access_control_request_method;  ///< a CORS preflight's Access-Control-Request-Method, "" if absent
  std::string if_none_match;                  ///< the If-None-Match header, "" if absent
  std::string websocket_protocol;             ///< an upgrade's Sec-WebSocket-Protocol (offered, "a, b"), "" if absent
  std::string body;                           ///< the raw body (already within the size limit)
  std::string client;                         ///< who sent it, for rate limits and logs: "127.0.0.1:5123"
  std::string client_key;                     ///< the rate-limit bucket it counts against (address or socket)
  std::string scheme = "http";                ///< "https" when a trusted proxy says so (X-Forwarded-Proto)
};

/// One HTTP response; the transport adds Content-Length, Server and the connection headers.
struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  ///< extra headers (Allow, ETag, …)
  bool head_only = false;     ///< answer a HEAD: send the headers and Content-Length of body, not body
  std::string error_message;  ///< an error response's message (what the server logs), "" otherwise
};

/// Decodes %XX escapes (and, when `plus_is_space`, '+' as in query strings). Returns false on a
/// malformed escape or a decoded NUL byte; `out` is then unspecified.
bool percent_decode(std::string_view in, std::string& out, bool plus_is_space);

/// Splits a request target "/p/a?x=1&y" into a decoded path and query map. Returns false when
/// the target is not origin-form (must start with '/') or an escape is malformed.
bool parse_target(std::string_view target, std::string& path, std::map<std::string, std::string>& query);

/// A JSON response with `status` (invalid UTF-8 replaced).
HttpResponse json_response(int status, const nlohmann::json& body);

}  // namespace psplab::net
