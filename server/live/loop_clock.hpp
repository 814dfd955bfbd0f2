#pragma once
// The simulation thread's clock and its wake-up: CLOCK_MONOTONIC nanoseconds (steady_clock's
// clock), an absolute sleep, and the sleep-then-spin wake-up that real-time Linux practice uses on
// a stock kernel (sleep until a spin window before the deadline, then poll the clock), plus the
// thread settings that make the sleep itself punctual (timer slack, CPU pinning).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace psplab::live {

/// CLOCK_MONOTONIC now [ns].
std::int64_t now_ns();

/// An interval of now_ns() [ns] in seconds, as a steady-clock interval converts to double seconds:
/// the compute time the loop gives each step (Simulation::step_plant), which the recorded compute
/// times take back bit for bit (session_past.hpp, compute_ticks).
double interval_seconds(std::int64_t ns);

/// Sleeps until `deadline_ns` (CLOCK_MONOTONIC, absolute), through signals.
void sleep_until(std::int64_t deadline_ns);

/// Sleeps until `spin_ns` before `deadline_ns`, then polls the clock until the deadline. Returns
/// the time spent polling [ns] (0 when the sleep woke late, past the deadline, or spin_ns = 0).
std::int64_t wake_at(std::int64_t deadline_ns, std::int64_t spin_ns);

/// The calling thread's CPU time so far [ns] (CLOCK_THREAD_CPUTIME_ID).
std::int64_t thread_cpu_ns();

/// Sets the calling thread's timer slack to 1 ns (Linux: the default 50 µs lets a sleep end that
/// much late). Returns whether it was set.
bool tighten_timer_slack();

/// Locks the process's memory, now and future (mlockall), so that the simulation thread never waits
/// on a page fault — only when RLIMIT_MEMLOCK is unlimited, since under a finite limit later
/// allocations would fail instead. Threads made after it get kLockedThreadStack of stack (a locked
/// stack is resident whole). Returns a log line saying what was done and why.
std::string lock_memory();
/// [bytes] of stack of the threads made after lock_memory() locked the memory.
inline constexpr std::size_t kLockedThreadStack = std::size_t{2} << 20;

/// The CPUs this process may run on, in order.
std::vector<int> allowed_cpus();

/// allowed_cpus() without `cpu` (all of them when that would leave none).
std::vector<int> cpus_except(int cpu);

/// Pins the calling thread to `cpus` (an empty list: leaves it as it is). "" on success, else why not.
std::string pin_thread(const std::vector<int>& cpus);

}  // namespace psplab::live
