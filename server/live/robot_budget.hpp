#pragma once
// How many robots one simulation thread steps in real time on this machine: the cost of one
// robot's control period measured at the start (CPU time, the best of a few short runs, so that a
// busy machine does not halve it), and the robots that fit a share of the period. `psplab serve
// --max-robots` defaults to it, so that the limit grows when the step gets cheaper.
#include <cstddef>

#include "engine/simulation.hpp"

namespace psplab::live {

/// Share of the control period the robots' steps may take: the rest is for the commands, the
/// publication of every sample, the spin before each deadline and the other threads' interruptions.
inline constexpr double kRobotPeriodShare = 0.5;

/// The CPU time of one control period of `sim` (a copy is stepped) [s]: the least of `rounds` runs
/// of `steps` steps, each on a fresh copy (one that faults counts the steps it made).
double measure_step_cost(const Simulation& sim, int rounds = 5, int steps = 400);

/// Robots whose steps fit kRobotPeriodShare of `period_s` at `step_cost_s` each (at least 1).
std::size_t robots_within(double period_s, double step_cost_s);

}  // namespace psplab::live
