#pragma once
// Commands per second per client (docs/protocol.md, "Limits"): one token bucket per client key (the remote
// address for REST, the socket for WebSocket commands). Thread-safe; the map is bounded.
#include <chrono>
#include <mutex>
#include <string>
#include <unordered_map>

namespace psplab::net {

/// A token bucket: holds at most `burst` tokens, refills at `rate` tokens per second.
struct TokenBucket {
  double tokens = 0;                               ///< [commands] available now
  std::chrono::steady_clock::time_point refilled;  ///< when `tokens` was last brought up to date

  /// Takes one token if there is one (after refilling for the time since `refilled`).
  bool take(double rate, double burst, std::chrono::steady_clock::time_point now);
};

/// Buckets by client key.
class RateLimiter {
 public:
  /// `rate` [commands/s] sustained, `burst` [commands] at once; rate ≤ 0 disables the limit.
  RateLimiter(double rate, double burst) : rate_(rate), burst_(burst) {}
  /// True when `key` may run one more command now.
  bool allow(const std::string& key);
  double rate() const { return rate_; }

 private:
  static constexpr std::size_t kMaxClients = 4096;  ///< buckets kept; full ones are forgotten first
  double rate_;
  double burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, TokenBucket> buckets_;
};

}  // namespace psplab::net
