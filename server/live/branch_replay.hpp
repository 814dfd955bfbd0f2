#pragma once
// A branch's start: the robots of a session at a past step, rebuilt from the anchor before it
// (session_past.hpp). Copies of the anchor's robots go through a LoopCore of their own, which applies
// the recorded changes at their steps and steps every robot exactly as the live loop did; the engine
// is deterministic but for Δt, the loop's run time in DGFNC's C_t, which the loop measures and hands
// to each step, so after each step every robot is given, in place of the replay's own, the compute
// time the live run measured (Simulation::set_last_compute_time). The branch's state at the step is
// the original's bit for bit.
#include "server/live/scenario_start.hpp"
#include "server/live/session_past.hpp"

namespace psplab::live {

/// Fills `out` with the robots of `plan.anchor` driven to `plan.at_step` (changes applied at their
/// steps, the ones at plan.at_step included; the ghosts keep their ids), the scenario info, the
/// trajectory object and the scenario timeline's entries still pending then. A ghost stopped by a
/// fault is left out, as a Fork leaves it out. Throws BranchError
/// (conflict) if the main robot stopped on a fault before the step or a compute time is missing.
void replay_branch(const BranchPlan& plan, ScenarioStart& out);

}  // namespace psplab::live
