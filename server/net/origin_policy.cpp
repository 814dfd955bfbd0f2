#include "server/net/origin_policy.hpp"

#include <algorithm>
#include <cctype>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include "server/classroom/access.hpp"
#include "server/net/api_error.hpp"

namespace psplab::net {

using classroom::is_loopback_host;
std::string ascii_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

namespace {

/// Every address of this machine's interfaces, as text ("192.168.1.20", "fe80::1").
void add_interface_addresses(std::set<std::string>& names) {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return;
  for (const ifaddrs* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr) continue;
    char text[INET6_ADDRSTRLEN] = {};
    if (a->ifa_addr->sa_family == AF_INET) {
      const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
      if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text)) names.insert(text);
    } else if (a->ifa_addr->sa_family == AF_INET6) {
      const auto* in6 = reinterpret_cast<const sockaddr_in6*>(a->ifa_addr);
      if (::inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof text)) names.insert(ascii_lower(text));
    }
  }
  ::freeifaddrs(list);
}

/// The machine's host name, its canonical (fully qualified) name and its mDNS name.
void add_host_names(std::set<std::string>& names) {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return;
  names.insert(ascii_lower(name));
  names.insert(ascii_lower(name) + ".local");
  addrinfo hints{};
  hints.ai_flags = AI_CANONNAME;
  addrinfo* info = nullptr;
  if (::getaddrinfo(name, nullptr, &hints, &info) == 0) {
    if (info && info->ai_canonname) names.insert(ascii_lower(info->ai_canonname));
    ::freeaddrinfo(info);
  }
}

/// Whether `content_type`'s media type (before any ';' parameters) is application/json or application/*+json.
bool is_json_content(std::string_view content_type) {
  std::string type = ascii_lower(content_type.substr(0, content_type.find(';')));
  const auto first = type.find_first_not_of(" \t");
  if (first == std::string::npos) return false;
  type = type.substr(first, type.find_last_not_of(" \t") - first + 1);
  return type == "application/json" || (type.starts_with("application/") && type.ends_with("+json"));
}

}  // namespace

std::string host_name_of(std::string_view host_header) {
  if (host_header.starts_with("[")) {
    const auto close = host_header.find(']');
    return ascii_lower(host_header.substr(1, close == std::string_view::npos ? std::string_view::npos : close - 1));
  }
  const auto colon = host_header.find(':');
  if (colon != std::string_view::npos && host_header.find(':', colon + 1) == std::string_view::npos)
    host_header = host_header.substr(0, colon);  // one colon: name:port (more: a bare IPv6 address)
  return ascii_lower(host_header);
}

bool is_write(const HttpRequest& request) {
  return request.method != "GET" && request.method != "HEAD" && request.method != "OPTIONS";
}

OriginPolicy::OriginPolicy(const OriginPolicyConfig& config) : allow_origins_(config.allow_origins) {
  host_names_ = {"localhost", "127.0.0.1", "::1"};
  const std::string listen = host_name_of(config.listen_host);
  host_names_.insert(listen);  // the printed URL names it
  if (listen == "0.0.0.0" || listen == "::") {
    add_interface_addresses(host_names_);
    add_host_names(host_names_);
  } else if (!is_loopback_host(listen)) {
    add_host_names(host_names_);
  }
  for (const std::string& h : config.allow_hosts) {
    if (h == "*")
      any_host_ = true;
    else
      host_names_.insert(host_name_of(h));
  }
}

OriginPolicy::OriginPolicy(std::set<std::string> host_names, std::vector<std::string> allow_origins)
    : host_names_(std::move(host_names)), allow_origins_(std::move(allow_origins)) {}

bool OriginPolicy::host_allowed(std::string_view host_header) const {
  if (any_host_ || host_header.empty()) return true;  // HTTP/1.0 without Host: no browser sends that
  const std::string name = host_name_of(host_header);
  return host_names_.count(name) != 0 || (name.starts_with("127.") && is_loopback_host(name));
}

bool OriginPolicy::cross_origin_allowed(std::string_view origin) const {
  const std::string o = ascii_lower(origin);
  return std::any_of(allow_origins_.begin(), allow_origins_.end(),
                     [&](const std::string& a) { return a == "*" || ascii_lower(a) == o; });
}

bool OriginPolicy::origin_allowed(const HttpRequest& request) const {
  if (request.origin.empty()) return true;  // not sent by a browser page
  if (request.origin != "null" && ascii_lower(request.origin) == request.scheme + "://" + ascii_lower(request.host))
    return true;
  return cross_origin_allowed(request.origin);
}

std::optional<HttpResponse> OriginPolicy::check(const HttpRequest& request, bool upgrade) const {
  if (!host_allowed(request.host)) {
    std::string names;
    for (const std::string& n : host_names_) names += (names.empty() ? "" : ", ") + n;
    return error_response(
        403, "forbidden_host",
        "Host '" + request.host + "' is not a name of this server (" + names + "; --allow-host adds one)", "host");
  }
  if ((upgrade || is_write(request)) && !origin_allowed(request))
    return error_response(
        403, "forbidden_origin",
        "a page from " + request.origin + " may not change this server (its own pages may; --allow-origin adds others)",
        "origin");
  const bool body_method = request.method == "POST" || request.method == "PUT" || request.method == "PATCH";
  if ((body_method || (is_write(request) && !request.body.empty())) && !is_json_content(request.content_type))
    return error_response(
        415, "unsupported_media_type",
        "writes take 'Content-Type: application/json' (even without a body), got '" + request.content_type + "'",
        "content-type");
  return std::nullopt;
}

HttpResponse OriginPolicy::options(const HttpRequest& request, const std::string& allow) const {
  const std::string methods = allow + ", OPTIONS";
  if (!request.origin.empty() && !request.access_control_request_method.empty()) {  // a CORS preflight
    if (!cross_origin_allowed(request.origin))
      return error_response(403, "forbidden_origin",
                            "a page from " + request.origin + " may not call this server (--allow-origin adds it)",
                            "origin");
    HttpResponse r;
    r.status = 204;
    r.headers = cors_headers(request);
    r.headers.emplace_back("Access-Control-Allow-Methods", methods);
    r.headers.emplace_back("Access-Control-Allow-Headers", "Authorization, Content-Type");
    r.headers.emplace_back("Access-Control-Max-Age", "600");
    return r;
  }
  HttpResponse r;
  r.status = 204;
  r.headers.emplace_back("Allow", methods);
  return r;
}

std::vector<std::pair<std::string, std::string>> OriginPolicy::cors_headers(const HttpRequest& request) const {
  if (request.origin.empty() || !cross_origin_allowed(request.origin)) return {};
  return {{"Access-Control-Allow-Origin", request.origin}, {"Vary", "Origin"}};
}

}  // namespace psplab::net
