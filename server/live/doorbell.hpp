#pragma once
// How the simulation thread wakes its session's worker without ever blocking: the worker announces
// that it sleeps, checks its queue once more, and sleeps on a futex with a timeout; the simulation
// thread, after handing items over, rings — one atomic load when the worker is awake, one futex
// wake when it sleeps. A worker that polled every millisecond instead cost about 0.7 % of a CPU
// per session (docs/load.md, "A class").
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
    sleeping_.store(true);
    std::atomic_thread_fence(std::memory_order_seq_cst);  // the announcement before the second look
    if (!ready()) sleep(seen, timeout);
    sleeping_.store(false);
  }

 private:
  void sleep(std::uint32_t seen, std::chrono::nanoseconds timeout);

  std::atomic<std::uint32_t> bell_{0};
  std::atomic<bool> sleeping_{false};
};

}  // namespace psplab::live
