#pragma once
// The expensive routes' own thread (minutes of history, a library upload or file): they never run
// on the I/O threads that answer /healthz, the other requests and the streams, as nginx hands
// blocking work to its thread pool. At most `capacity` of them wait or run at once; the router
// answers the next one 503 `busy` with Retry-After.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace psplab::net {

class HeavyWork {
 public:
  /// Starts `threads` threads (they inherit the caller's CPU affinity: make it after the pinning).
  HeavyWork(std::size_t threads, std::size_t capacity);
  /// Drops what still waits (its clients are gone at shutdown) and joins the threads.
  ~HeavyWork();
  HeavyWork(const HeavyWork&) = delete;
  HeavyWork& operator=(const HeavyWork&) = delete;

  /// Queues `job` unless `capacity` jobs wait or run; returns whether it was queued.
  bool try_post(std::function<void()> job);
  std::size_t capacity() const { return capacity_; }
  /// Jobs refused so far because `capacity` were under way.
  std::uint64_t refused() const;
  /// Jobs waiting or running now (a job counts until it returns, after it has answered).
  std::size_t under_way() const;

 private:
  void run();

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> jobs_;
  std::size_t running_ = 0;
  std::uint64_t refused_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace psplab::net
