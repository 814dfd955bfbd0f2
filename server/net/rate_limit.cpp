#include "server/net/rate_limit.hpp"

#include <algorithm>

namespace psplab::net {

bool TokenBucket::take(double rate, double burst, std::chrono::steady_clock::time_point now) {
  const double elapsed = std::chrono::duration<double>(now - refilled).count();
  tokens = std::min(burst, tokens + std::max(0.0, elapsed) * rate);
  refilled = now;
  if (tokens < 1) return false;
  tokens -= 1;
  return true;
}

bool RateLimiter::allow(const std::string& key) {
  if (rate_ <= 0) return true;
  const auto now = std::chrono::steady_clock::now();
  const std::lock_guard lock(mutex_);
  auto it = buckets_.find(key);
  if (it == buckets_.end()) {
    if (buckets_.size() >= kMaxClients) {  // forget clients whose bucket has refilled: they lose nothing
      std::erase_if(buckets_, [&](auto& entry) {
        TokenBucket probe = entry.second;
        probe.take(rate_, burst_, now);
        return probe.tokens + 1 >= burst_;
      });
      if (buckets_.size() >= kMaxClients) buckets_.clear();
    }
    it = buckets_.emplace(key, TokenBucket{burst_, now}).first;
  }
  return it->second.take(rate_, burst_, now);
}

}  // namespace psplab::net
