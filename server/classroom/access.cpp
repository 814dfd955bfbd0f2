#include "server/classroom/access.hpp"

#include <cctype>
#include <random>
#include <stdexcept>

namespace psplab::classroom {

AccessPolicy::AccessPolicy(std::optional<std::string> token, bool open_writes) : token_(std::move(token)) {
  if (token_ && open_writes) throw std::invalid_argument("--token and --open-writes exclude each other");
  if (!token_ && !open_writes) token_ = generate_token();
}

std::optional<std::string_view> bearer_token(std::string_view authorization) {
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.size() < kBearer.size()) return std::nullopt;
  for (std::size_t i = 0; i < kBearer.size(); ++i)  // the scheme is case-insensitive (RFC 7235)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) !=
        std::tolower(static_cast<unsigned char>(kBearer[i])))
      return std::nullopt;
  return authorization.substr(kBearer.size());
}

std::string_view AccessPolicy::check_header(std::string_view authorization) const {
  if (!token_) return {};
  const auto token = bearer_token(authorization);
  return token ? check_token(*token) : std::string_view{"missing"};
}

std::string_view AccessPolicy::check_token(std::string_view token) const {
  if (!token_) return {};
  if (token.empty()) return "missing";
  return constant_time_equal(token, *token_) ? std::string_view{} : std::string_view{"invalid"};
}

bool is_loopback_host(std::string_view host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  if (host.starts_with("::ffff:")) host.remove_prefix(7);
  return host.starts_with("127.");
}

std::string generate_token() {
  std::random_device device;  // /dev/urandom on Linux
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t word = device();
    for (int nibble = 0; nibble < 8; ++nibble) token.push_back(kHex[(word >> (4 * nibble)) & 0xf]);
  }
  return token;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;  // the length of a token is no secret
  unsigned diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i]);
  return diff == 0;
}

}  // namespace psplab::classroom
