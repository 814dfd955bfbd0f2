#pragma once
// The class code against guessing (docs/protocol.md, "Sessions"): a code a person can type but
// not guess (kClassCodeLength characters of a 32-letter alphabet without look-alikes, 50 bits),
// read forgivingly (any case, spaces and dashes ignored, I and L as 1, O as 0), and a per-address
// backoff: after kFreeWrongCodes wrong codes, each further one from that address locks it out for
// twice as long as the last (1 s, 2 s, 4 s, … at most kMaxCodeBackoff), during which even a right
// code is refused with a time to retry. An address that stays quiet for kForgetAfter is forgotten.
// Counts every refusal for /metrics. Thread-safe.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace psplab::classroom {

inline constexpr std::size_t kClassCodeLength = 10;
/// Crockford's base-32 digits: no I, L, O or U.
inline constexpr std::string_view kClassCodeAlphabet = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
inline constexpr int kFreeWrongCodes = 5;
inline constexpr std::chrono::seconds kMaxCodeBackoff{300};
inline constexpr std::chrono::seconds kForgetAfter{900};
inline constexpr std::size_t kMaxGuardedAddresses = 10000;

/// A new class code from the OS random source.
std::string generate_class_code();
/// `typed` as the code it stands for: upper case, spaces and dashes dropped, I/L → 1, O → 0.
std::string normalise_class_code(std::string_view typed);

/// What the guard counted since the start.
struct CodeFigures {
  std::uint64_t wrong = 0;       ///< wrong codes
  std::uint64_t backed_off = 0;  ///< attempts refused while their address was locked out
};

class CodeGuard {
 public:
  using Clock = std::chrono::steady_clock;
  /// Checks `typed` against `code` for a caller at `address`: nothing when it is right; otherwise
  /// how long the address must wait before it tries again (zero: wrong, try again at once).
  struct Verdict {
    bool right = false;
    Clock::duration retry_after{};  ///< > 0: locked out for this long (the code was not even checked)
  };
  Verdict check(std::string_view address, std::string_view typed, std::string_view code, Clock::time_point now);
  CodeFigures figures() const;

 private:
  struct Record {
    int wrong = 0;
    Clock::time_point last{}, locked_until{};
    Clock::duration backoff{};
  };
  mutable std::mutex mutex_;
  std::map<std::string, Record, std::less<>> records_;
  CodeFigures figures_;
};

}  // namespace psplab::classroom
