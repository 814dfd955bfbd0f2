#pragma once
// Which pages and names may reach the server (docs/protocol.md, "Hosts and origins"), as Jupyter
// does it: a Host header must name the server (so a DNS-rebinding page cannot read or drive it), a
// browser page's Origin must be the server's own (or one given with --allow-origin) on every write
// and on the /ws upgrade, and writes with a body say `Content-Type: application/json` (which a
// cross-site form or a "simple" fetch cannot send without a CORS preflight). Requests without
// Origin (curl, scripts, probes) are not from a page and pass the origin check.
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "server/net/http_message.hpp"

namespace psplab::net {

/// What the command line says about names and origins.
struct OriginPolicyConfig {
  std::string listen_host = "127.0.0.1";   ///< --host: the address the server listens on
  std::vector<std::string> allow_hosts;    ///< --allow-host: more names (or "*": any name)
  std::vector<std::string> allow_origins;  ///< --allow-origin: other page origins ("http://a:8000", or "*")
};

/// The names and origins in force for the whole server; fixed at start.
class OriginPolicy {
 public:
  /// The loopback names, plus, when listening on another address, that address; when listening
  /// on every address (0.0.0.0, ::), the machine's addresses and host names too; plus allow_hosts.
  explicit OriginPolicy(const OriginPolicyConfig& config);
  /// Exactly these host names (lower case, no port) and origins: for tests.
  OriginPolicy(std::set<std::string> host_names, std::vector<std::string> allow_origins);

  /// The refusal of `request` (403 forbidden_host, 403 forbidden_origin, 415 unsupported_media_type),
  /// or nullopt when it may go on. `upgrade`: a WebSocket upgrade, checked like a write.
  std::optional<HttpResponse> check(const HttpRequest& request, bool upgrade = false) const;

  /// The answer to an OPTIONS request whose path allows `allow` ("GET, HEAD, POST"): 204 with
  /// Allow, and for a CORS preflight from an --allow-origin page the Access-Control-Allow-* headers;
  /// 403 forbidden_origin for a preflight from any other page.
  HttpResponse options(const HttpRequest& request, const std::string& allow) const;

  /// The CORS headers a response to `request` carries: Access-Control-Allow-Origin for a page of
  /// an --allow-origin origin, nothing otherwise (the server's own pages need none).
  std::vector<std::pair<std::string, std::string>> cors_headers(const HttpRequest& request) const;

  /// The host names a Host header may carry (for the start line and the refusal message).
  const std::set<std::string>& host_names() const { return host_names_; }

 private:
  bool host_allowed(std::string_view host_header) const;
  bool origin_allowed(const HttpRequest& request) const;
  bool cross_origin_allowed(std::string_view origin) const;

  std::set<std::string> host_names_;
  bool any_host_ = false;
  std::vector<std::string> allow_origins_;
};

/// `s` with its ASCII letters in lower case (host names and header tokens compare so).
std::string ascii_lower(std::string_view s);

/// The name of a Host header value, lower case, without port or IPv6 brackets:
/// "Example.org:8080" → "example.org", "[::1]:8080" → "::1".
std::string host_name_of(std::string_view host_header);

/// Whether `request` writes: every method but GET, HEAD and OPTIONS.
bool is_write(const HttpRequest& request);

}  // namespace psplab::net
