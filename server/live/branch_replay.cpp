#include "server/live/branch_replay.hpp"

#include <string>

#include "server/live/loop_parts.hpp"

namespace psplab::live {
namespace {

constexpr std::size_t kReplayRing = 2;           ///< samples per robot: the replay reads none back
constexpr std::size_t kReplayOutbox = 1u << 12;  ///< replies and events, drained every step

/// The start a LoopCore takes: copies of the anchor's robots.
ScenarioStart start_of(const PastAnchor& a) {
  ScenarioStart s;
  s.info = a.info;
  s.trajectory = a.trajectory ? *a.trajectory : nlohmann::json::object();
  s.main.emplace(*a.main);
  for (std::size_t k = 0; k < s.ghosts.size(); ++k)
    if (a.ghosts[k]) s.ghosts[k].emplace(*a.ghosts[k]);
  s.ghost_ids = a.ghost_ids;
  s.next_ghost = a.next_ghost;
  set_timeline(s, a.timeline);
  return s;
}

}  // namespace

void replay_branch(const BranchPlan& plan, ScenarioStart& out) {
  const PastAnchor& a = *plan.anchor;
  LoopParts loop(start_of(a), kReplayRing, kReplayOutbox, "branch");
  LoopCore& core = *loop.core;
  const auto measured = [&](std::int64_t step) {
    return [&plan, step, &a](RobotId robot) {
      for (const ComputeTimes& t : plan.compute)
        if (t.robot == robot && step >= t.first_step && step - t.first_step < static_cast<std::int64_t>(t.ns.size()))
          return compute_seconds(t.ns[static_cast<std::size_t>(step - t.first_step)]);
      throw BranchError(ErrorCode::conflict, gap_text(robot, a.step, plan.at_step));
    };
  };
  auto next = plan.changes.begin();
  for (std::int64_t step = a.step;; ++step) {
    for (; next != plan.changes.end() && next->step == step; ++next) loop.apply(next->command);
    loop.drain();  // through the replay's own book: it follows the trajectory object and the info
    if (step == plan.at_step) break;
    if (core.faulted())
      throw BranchError(ErrorCode::conflict, "the main robot stopped on a fault at step " + std::to_string(step) +
                                                 ": branch at or before it");
    core.step(0);
    core.set_compute_times(measured(step));
  }
  auto into = std::make_shared<ScenarioStart>();
  loop.apply(Fork{into});
  loop.drain();
  out = std::move(*into);
}

}  // namespace psplab::live
