#include "server/cli/serve_links.hpp"

#include "server/io/json_input.hpp"

namespace psplab {

PublicUrl parse_public_url(const std::string& text) {
  const std::size_t scheme_end = text.find("://");
  const std::string scheme = scheme_end == std::string::npos ? "" : text.substr(0, scheme_end);
  if (scheme != "http" && scheme != "https")
    throw InputError("--public-url", "must start with https:// or http:// (e.g. https://psplab.school.edu/)");
  const std::size_t host_start = scheme_end + 3;
  const std::size_t slash = text.find('/', host_start);
  const std::string authority = text.substr(host_start, slash - host_start);
  if (slash != std::string::npos && slash + 1 != text.size())
    throw InputError("--public-url", "must be an origin with the path / only (the server answers at the root)");
  if (authority.empty() || authority.find_first_of("@?# \t") != std::string::npos)
    throw InputError("--public-url", "must name a host (e.g. https://psplab.school.edu/)");
  std::string host = authority;
  if (host.starts_with('['))
    host = host.substr(0, host.find(']') + 1);
  else
    host = host.substr(0, host.find(':'));
  return {scheme + "://" + authority, host};
}

std::string listen_origin(const std::string& host, unsigned short port) {
  return "http://" + (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

std::vector<std::string> start_links(const std::string& origin, const std::optional<std::string>& token,
                                     const std::string& class_code) {
  std::vector<std::string> lines{origin + "/" + (token ? "?token=" + *token : ""),
                                 "class link: " + origin + "/join?class=" + class_code};
  if (token) lines.push_back("teacher's view: " + origin + "/teacher?token=" + *token);
  return lines;
}

}  // namespace psplab
