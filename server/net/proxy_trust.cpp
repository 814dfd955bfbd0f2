#include "server/net/proxy_trust.hpp"

#include <arpa/inet.h>

#include <algorithm>

#include "server/io/json_input.hpp"
#include "server/net/origin_policy.hpp"

namespace psplab::net {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// The comma-separated values of a header, trimmed, left to right.
std::vector<std::string_view> split_list(std::string_view header) {
  std::vector<std::string_view> out;
  while (!header.empty()) {
    const std::size_t comma = std::min(header.find(','), header.size());
    if (const auto v = trim(header.substr(0, comma)); !v.empty()) out.push_back(v);
    header.remove_prefix(std::min(header.size(), comma + 1));
  }
  return out;
}

/// A node of Forwarded's for= or X-Forwarded-For without quotes and port: "[::1]:80" → "::1".
std::string_view strip_node(std::string_view node) {
  if (node.size() >= 2 && node.front() == '"' && node.back() == '"') node = node.substr(1, node.size() - 2);
  if (node.starts_with('[')) return node.substr(1, node.find(']') - 1);
  if (const std::size_t colon = node.find(':'); colon != std::string_view::npos && node.rfind(':') == colon)
    return node.substr(0, colon);  // v4 with a port
  return node;
}

/// The value of parameter `name` ("for", "proto") in one Forwarded element "for=a;proto=https".
std::string_view forwarded_param(std::string_view element, std::string_view name) {
  while (!element.empty()) {
    const std::size_t semi = std::min(element.find(';'), element.size());
    const std::string_view pair = trim(element.substr(0, semi));
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && ascii_lower(trim(pair.substr(0, eq))) == name) return trim(pair.substr(eq + 1));
    element.remove_prefix(std::min(element.size(), semi + 1));
  }
  return {};
}

bool in_range(const std::array<unsigned char, 16>& a, const std::array<unsigned char, 16>& base, int bits) {
  for (int i = 0; i < 16 && bits > 0; ++i, bits -= 8) {
    const unsigned mask = bits >= 8 ? 0xffu : (0xffu << (8 - bits)) & 0xffu;
    if ((a[i] & mask) != (base[i] & mask)) return false;
  }
  return true;
}

}  // namespace

std::optional<std::array<unsigned char, 16>> parse_address(std::string_view text) {
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') text = text.substr(1, text.size() - 2);
  const std::string s(text);
  std::array<unsigned char, 16> out{};
  unsigned char v4[4];
  if (inet_pton(AF_INET, s.c_str(), v4) == 1) {
    out[10] = out[11] = 0xff;
    std::copy(v4, v4 + 4, out.begin() + 12);
    return out;
  }
  if (inet_pton(AF_INET6, s.c_str(), out.data()) == 1) return out;
  return std::nullopt;
}

ProxyTrust::ProxyTrust(const std::vector<std::string>& cidrs) {
  for (const std::string& cidr : cidrs) {
    const std::size_t slash = cidr.find('/');
    const std::string_view address = std::string_view(cidr).substr(0, slash);
    const auto base = parse_address(address);
    const bool v4 = address.find(':') == std::string_view::npos;
    const int max_bits = v4 ? 32 : 128;
    int bits = max_bits;
    if (slash != std::string::npos)
      bits = static_cast<int>(parse_integer_argument(cidr.substr(slash + 1), "--trusted-proxy", 0, max_bits));
    if (!base)
      throw InputError("--trusted-proxy", "'" + cidr + "' is not an address or a CIDR range (10.0.0.0/8, fd00::/8)");
    ranges_.push_back({*base, v4 ? bits + 96 : bits});
  }
}

bool ProxyTrust::trusted(std::string_view address) const {
  const auto a = parse_address(address);
  return a && std::any_of(ranges_.begin(), ranges_.end(), [&](const Range& r) { return in_range(*a, r.base, r.bits); });
}

ProxyTrust::Client ProxyTrust::resolve(std::string_view peer, std::string_view forwarded,
                                       std::string_view x_forwarded_for, std::string_view x_forwarded_proto) const {
  Client client{std::string(peer), "http", false};
  if (!trusted(peer)) return client;
  std::vector<std::string_view> chain;  // left (the first client) to right (the last proxy's peer)
  const std::vector<std::string_view> protos = split_list(x_forwarded_proto);
  std::string_view proto = protos.empty() ? std::string_view{} : protos.back();
  if (!forwarded.empty()) {
    for (std::string_view element : split_list(forwarded)) {
      if (const auto node = forwarded_param(element, "for"); !node.empty()) chain.push_back(strip_node(node));
      if (const auto p = forwarded_param(element, "proto"); !p.empty()) proto = p;
    }
  } else {
    for (std::string_view node : split_list(x_forwarded_for)) chain.push_back(strip_node(node));
  }
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    if (!parse_address(*it)) break;  // "unknown" or an obfuscated node: the last trusted hop is the client
    client.address = std::string(*it);
    client.forwarded = true;
    if (!trusted(*it)) break;
  }
  if (const std::string p = ascii_lower(trim(proto)); p == "https" || p == "http") client.scheme = p;
  return client;
}

}  // namespace psplab::net
