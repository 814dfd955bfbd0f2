#pragma once
// The server's write rule (docs/protocol.md, "Access"); a class's students' tokens are the classroom's
// (classroom.hpp), and who may do what is rights.hpp's. Reads are open to everyone. Writes (REST methods
// other than GET/HEAD, socket commands that change something) need the bearer token on every
// address, loopback included: the --token value, or one generated at start (as Jupyter does).
// Only --open-writes opens them.
#include <optional>
#include <string>
#include <string_view>

namespace psplab::classroom {

/// The write rule in force for the whole server; fixed at start.
class AccessPolicy {
 public:
  /// `token`: the --token value or nothing; `open_writes`: --open-writes. Generates a token when
  /// neither is given.
  AccessPolicy(std::optional<std::string> token, bool open_writes);

  /// The token writes need, if any.
  const std::optional<std::string>& token() const { return token_; }
  /// True when anyone may write (--open-writes).
  bool writes_open() const { return !token_; }

  /// Checks an `Authorization` header value. Returns "" when the write is allowed, otherwise the
  /// refusal: "missing" (no bearer credentials → 401) or "invalid" (wrong token → 403).
  std::string_view check_header(std::string_view authorization) const;
  /// Checks a bare token (socket ?token= or message token); "" when allowed, "missing"/"invalid".
  std::string_view check_token(std::string_view token) const;

 private:
  std::optional<std::string> token_;
};

/// The token of an `Authorization: Bearer T` header value (the scheme in any case), or nothing
/// for another scheme or no credentials.
std::optional<std::string_view> bearer_token(std::string_view authorization);

/// True for 127.0.0.0/8, ::1, ::ffff:127.x.y.z and "localhost".
bool is_loopback_host(std::string_view host);

/// 128 bits from the OS random source as 32 hex digits.
std::string generate_token();

/// Compares equal-length strings without an early exit, so timing does not reveal a matching prefix.
bool constant_time_equal(std::string_view a, std::string_view b);

}  // namespace psplab::classroom
