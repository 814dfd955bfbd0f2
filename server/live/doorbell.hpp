#pragma once
// How the simulation thread wakes its session's worker without ever blocking: the worker announces
// that it sleeps, checks its queue once more, and sleeps on a futex with a timeout; the simulation
// thread, after handing items over, rings — one atomic read-modify-write when the worker is awake, one futex
// wake when it sleeps. A worker that polled every millisecond instead cost about 0.7 % of a CPU
// per session (docs/load.md, "A class"). Both sides end their part with a read-modify-write of
// `sleeping_` (no fences, which ThreadSanitizer cannot see): one of the two comes first in its
// order, and either the ringer's reads the worker asleep, or the worker's reads the ringer's and
// with it (acquire after release) whatever was handed over before the ring.
#include <atomic>
#include <chrono>
#include <cstdint>

namespace psplab::live {

class Doorbell {
 public:
  /// Producer (any thread, never blocks): wakes the consumer if it sleeps in wait().
  void ring();
  /// Consumer: returns at once if `ready()` (asked after the sleep is announced, so that an item
  /// published just before cannot be missed), else sleeps until ring() or `timeout`.
  template <class Ready>
  void wait(std::chrono::nanoseconds timeout, Ready ready) {
    const std::uint32_t seen = bell_.load();
    sleeping_.exchange(1);  // the announcement, before the second look
    if (!ready()) sleep(seen, timeout);
    sleeping_.store(0);
  }

 private:
  void sleep(std::uint32_t seen, std::chrono::nanoseconds timeout);

  std::atomic<std::uint32_t> bell_{0};
  std::atomic<std::uint32_t> sleeping_{0};  ///< 1 while the consumer is in wait()
};

}  // namespace psplab::live
