#include "server/live/doorbell.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

namespace psplab::live {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t), "the futex word is the atomic itself");

void Doorbell::ring() {
  // either the consumer's second look at its queue sees the item, or this sees it asleep: a
  // read-modify-write (that changes nothing), not a load, so that it is ordered with wait()'s
  if (sleeping_.fetch_or(0) == 0) return;
  bell_.fetch_add(1);
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&bell_), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
}

void Doorbell::sleep(std::uint32_t seen, std::chrono::nanoseconds timeout) {
  const auto ns = timeout.count();
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  // returns at once if the bell rang since `seen` (EAGAIN), on a ring, a signal or the timeout
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&bell_), FUTEX_WAIT_PRIVATE, seen, &ts, nullptr, 0);
}

}  // namespace psplab::live
