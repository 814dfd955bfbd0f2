#include "server/live/loop_clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace psplab::live {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double interval_seconds(std::int64_t ns) {
  return std::chrono::duration<double>(std::chrono::steady_clock::duration(std::chrono::nanoseconds(ns))).count();
}

void sleep_until(std::int64_t deadline_ns) {
  const timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000), static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::int64_t wake_at(std::int64_t deadline_ns, std::int64_t spin_ns) {
  if (spin_ns <= 0) {
    sleep_until(deadline_ns);
    return 0;
  }
  sleep_until(deadline_ns - spin_ns);
  const std::int64_t spin_from = now_ns();
  if (spin_from >= deadline_ns) return 0;
  std::int64_t t = spin_from;
  while (t < deadline_ns) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
    t = now_ns();
  }
  return t - spin_from;
}

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

bool tighten_timer_slack() { return prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0; }

std::string lock_memory() {
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) return std::string("memory not locked: ") + std::strerror(errno);
  if (limit.rlim_cur != RLIM_INFINITY)
    return "memory not locked: RLIMIT_MEMLOCK is " + std::to_string(limit.rlim_cur / 1024) +
           " KiB, not unlimited (ulimit -l unlimited; docker run --ulimit memlock=-1)";
  // Locked, a thread's whole stack is resident: the threads made from now on (a worker per
  // session) get 2 MiB instead of the usual 8.
  pthread_attr_t stacks;
  if (pthread_attr_init(&stacks) == 0) {
    if (pthread_attr_setstacksize(&stacks, kLockedThreadStack) == 0) pthread_setattr_default_np(&stacks);
    pthread_attr_destroy(&stacks);
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::string("memory not locked: ") + std::strerror(errno);
  return "memory locked (mlockall): no page faults on the simulation thread; threads made from now on have " +
         std::to_string(kLockedThreadStack >> 20) + " MiB stacks";
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

std::vector<int> cpus_except(int cpu) {
  std::vector<int> cpus = allowed_cpus();
  if (cpus.size() > 1) std::erase(cpus, cpu);
  return cpus;
}

std::string pin_thread(const std::vector<int>& cpus) {
  if (cpus.empty()) return "";
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) {
    if (c < 0 || c >= CPU_SETSIZE) return "no CPU " + std::to_string(c);
    CPU_SET(c, &set);
  }
  const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  return err == 0 ? "" : std::strerror(err);
}

}  // namespace psplab::live
