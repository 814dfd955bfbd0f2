#pragma once
// How many robots one simulation thread steps in real time on this machine: the cost of one
// robot's control period measured at the start (CPU time, the best of a few short runs, so that a
// busy machine does not halve it), and the robots that fit a share of the period. `psplab serve
// --max-robots` defaults to it, so that the limit grows when the step gets cheaper. And how many
// student sessions the machine holds (`psplab serve --max-sessions`' default).
#include <cstddef>
#include <cstdint>

#include "engine/simulation.hpp"

namespace psplab::live {

/// Share of the control period the robots' steps may take: the rest is for the commands, the
/// publication of every sample, the spin before each deadline and the other threads' interruptions.
inline constexpr double kRobotPeriodShare = 0.5;

/// The CPU time of one control period of `sim` (a copy is stepped) [s]: the least of `rounds` runs
/// of `steps` steps, each on a fresh copy stepped `warmup` steps first, untimed (the start from
/// rest takes RK4's substeps where the tracking robot takes one step a period); a copy that faults
/// counts the steps it made.
double measure_step_cost(const Simulation& sim, int rounds = 5, int steps = 400, int warmup = 1000);

/// Robots whose steps fit kRobotPeriodShare of `period_s` at `step_cost_s` each (at least 1).
std::size_t robots_within(double period_s, double step_cost_s);

/// The memory this process may use [bytes]: the machine's, or its control group's limit
/// (memory.max of cgroup v2, as a container's) when that is lower; 0 when neither can be read.
std::uint64_t usable_memory_bytes();

/// Student sessions per core: the I/O threads' share of a class (200 sockets at 60 Hz took 0.39 of
/// a core here, docs/load.md), with room for the teacher's views and the students' requests.
inline constexpr std::size_t kSessionsPerCore = 100;
/// Memory a student session may hold once its history and past are full (11.3 MiB measured,
/// docs/load.md), with headroom for its sockets' buffers.
inline constexpr std::uint64_t kSessionMemoryBytes = 16ull << 20;
/// Share of the machine's (or the container's) memory the students' sessions may take.
inline constexpr double kSessionMemoryShare = 0.5;

/// The default of --max-sessions: kSessionsPerCore per core, no more than kSessionMemoryShare of
/// `memory_bytes` at kSessionMemoryBytes each, and no more than the robots allow (one each, the
/// teacher's included); at least 1.
std::size_t sessions_within(unsigned cores, std::uint64_t memory_bytes, std::size_t max_robots);

}  // namespace psplab::live
