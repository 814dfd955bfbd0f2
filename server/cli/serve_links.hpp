#pragma once
// The links `psplab serve` prints on stdout (docs/protocol.md, "Access"): the token link to click,
// the class link for the students and the teacher's view, all on the address people open: the
// --public-url, or the listening address.
#include <optional>
#include <string>
#include <vector>

namespace psplab {

/// A checked --public-url.
struct PublicUrl {
  std::string origin;  ///< "https://psplab.school.edu" (scheme, host, port if any; no slash)
  std::string host;    ///< "psplab.school.edu": the name the proxy sends in Host
};

/// Parses --public-url: http:// or https://, a host, maybe a port, and nothing after "/". Throws
/// InputError("--public-url", …) otherwise.
PublicUrl parse_public_url(const std::string& text);

/// The listening address as a link's origin: "http://127.0.0.1:8080", "http://[::1]:8080".
std::string listen_origin(const std::string& host, unsigned short port);

/// The start lines, the token link first: `origin`/?token=T (no query when writes are open), the
/// class link, and with a token the teacher's view.
std::vector<std::string> start_links(const std::string& origin, const std::optional<std::string>& token,
                                     const std::string& class_code);

}  // namespace psplab
