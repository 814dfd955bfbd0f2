#pragma once
// Who a request comes from behind a reverse proxy (docs/protocol.md, "Behind a proxy"): only for a
// connection from a --trusted-proxy address are the Forwarded / X-Forwarded-For and
// X-Forwarded-Proto headers believed; the client is the right-most forwarded address that is not
// itself a trusted proxy. From anyone else these headers are ignored. Beast-free: tested without sockets.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace psplab::net {

/// The --trusted-proxy ranges, fixed at start.
class ProxyTrust {
 public:
  /// `cidrs`: "10.0.0.0/8", "::1/128", "127.0.0.1" (one address). Throws InputError on
  /// --trusted-proxy naming a value that is not an address or a CIDR range.
  explicit ProxyTrust(const std::vector<std::string>& cidrs = {});

  /// True when `address` (IPv4, IPv6 or IPv4-mapped IPv6, no port) is in a trusted range.
  bool trusted(std::string_view address) const;
  bool any() const { return !ranges_.empty(); }

  /// The client and scheme of one request.
  struct Client {
    std::string address;     ///< the client's address (no port)
    std::string scheme;      ///< "http" or "https"
    bool forwarded = false;  ///< taken from the proxy's headers
  };
  /// The client of a request from `peer` (the TCP peer's address) carrying these header values
  /// ("" when absent): the peer itself unless it is trusted.
  Client resolve(std::string_view peer, std::string_view forwarded, std::string_view x_forwarded_for,
                 std::string_view x_forwarded_proto) const;

 private:
  struct Range {
    std::array<unsigned char, 16> base{};  ///< IPv6 (IPv4 mapped into ::ffff:0:0/96)
    int bits = 0;                          ///< prefix length, 0…128
  };
  std::vector<Range> ranges_;
};

/// The 16 bytes of an IPv4 (mapped), IPv6 or "[IPv6]" address; nothing for anything else.
std::optional<std::array<unsigned char, 16>> parse_address(std::string_view text);

}  // namespace psplab::net
