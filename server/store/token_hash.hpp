#pragma once
// What the store keeps of a session token: its SHA-256 (FIPS 180-4), never the token. Tokens are
// 128 random bits, so an unsalted hash cannot be searched back to one.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace psplab::store {

/// The SHA-256 digest of `data`.
std::array<std::uint8_t, 32> sha256(std::string_view data);

/// sha256(token) as 64 lowercase hex digits.
std::string token_hash(std::string_view token);

}  // namespace psplab::store
