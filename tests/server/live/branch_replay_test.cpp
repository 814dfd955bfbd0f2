// A branch rebuilt from the past equals the recorded run bit for bit: a run under measured loop
// timing (the compute times differ at every step) with gains, a push, a ghost, a trajectory and a
// removal between anchors, replayed to steps before, at and after each change.
#include "server/live/branch_replay.hpp"

#include <gtest/gtest.h>

#include "tests/server/live/live_testing.hpp"
#include "tests/server/live/past_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;
using testing::RecordedRun;

/// The branch at `at_step`: its state there, then one more step, against the recording.
void expect_branch_matches(const RecordedRun& run, std::int64_t at_step, std::optional<RobotId> ghost) {
  SCOPED_TRACE("branch at step " + std::to_string(at_step));
  ScenarioStart start;
  replay_branch(run.past.plan(at_step), start);
  ASSERT_TRUE(start.main);
  EXPECT_EQ(start.main->steps(), at_step);
  testing::expect_same_sample(start.main->last_sample(), run.sample(kMainRobot, at_step - 1));
  ASSERT_EQ(start.ghosts[0].has_value(), ghost.has_value());
  if (ghost) {
    EXPECT_EQ(start.ghost_ids[0], *ghost);
    testing::expect_same_sample(start.ghosts[0]->last_sample(), run.sample(*ghost, at_step - 1));
  }
  Simulation next(*start.main);  // the branch's first step is the original's at that step
  ASSERT_TRUE(next.step());
  testing::expect_same_sample(next.last_sample(), run.sample(kMainRobot, at_step));
}

TEST(BranchReplay, EveryStepOfTheRecordedRunIsReachedBitForBitThroughItsChanges) {
  RecordedRun run;
  run.apply(TakeAnchor{});
  run.steps(700);
  run.apply(R"({"op": "controller", "params": {"k1": 31}})");  // at 700
  run.steps(300);
  run.apply(R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse", "force": [0.2, 0, 0],
                "duration": 0.02})");  // at 1000
  run.steps(200);
  run.apply(AddGhost{"pid", {}});  // ghost 1 at 1200
  run.steps(400);
  run.apply(TakeAnchor{});                                // at 1600
  run.apply(R"({"op": "trajectory", "kind": "helix"})");  // blended on from where the robot is
  run.steps(500);
  run.apply(RemoveGhost{1});  // at 2100
  run.steps(300);
  const PastRange range = run.past.range();
  EXPECT_EQ(range.first_step, 0);
  EXPECT_EQ(range.last_step, 2400);
  EXPECT_EQ(range.anchors, 2u);
  ASSERT_GT(run.loop.core->main().controller(0).rules().size(), 0u);
  for (const std::int64_t at : {1, 350, 700, 701, 1000, 1100}) expect_branch_matches(run, at, std::nullopt);
  for (const std::int64_t at : {1201, 1599, 1600, 1601, 2099}) expect_branch_matches(run, at, RobotId{1});
  for (const std::int64_t at : {2101, 2399}) expect_branch_matches(run, at, std::nullopt);
  ScenarioStart at_gain;
  replay_branch(run.past.plan(700), at_gain);
  EXPECT_EQ(at_gain.main->controller(0).param("k1"), 31.0) << "a change at the step is in the branch";
  ScenarioStart late;
  replay_branch(run.past.plan(2000), late);
  EXPECT_EQ(late.trajectory["kind"], "helix") << "the trajectory object then";
  EXPECT_EQ(late.next_ghost, 2) << "the branch's next ghost is not numbered 1 again";
}

TEST(BranchReplay, TheTimelinesPendingEntriesGoWithTheBranchAndPlayAsInTheOriginal) {
  json scenario = testing::measured_circle();
  scenario["timeline"] = json::parse(R"([{"time": 0.6, "payload": 1.3},
    {"time": 1.5, "disturbance": {"channel": "tool_force", "profile": "impulse", "force": [5, 0, 0],
                                  "duration": 0.05}}])");
  RecordedRun run(scenario);
  run.apply(TakeAnchor{});
  run.steps(1000);
  run.apply(TakeAnchor{});  // at 1000: the payload applied, the push still to come
  run.steps(1000);
  for (const std::int64_t at : {500, 800, 1200}) {
    SCOPED_TRACE("branch at step " + std::to_string(at));
    ScenarioStart start;
    replay_branch(run.past.plan(at), start);
    ASSERT_EQ(start.timeline.size(), at < 600 ? 2u : 1u);
    EXPECT_EQ(start.timeline_times.back(), 1.5);
    LoopParts branch(std::move(start), 1u << 12, 1u << 12);
    for (std::int64_t step = at; step < 2000; ++step) {  // on as the original, fed its compute times
      ASSERT_TRUE(branch.core->step(0));
      branch.core->set_compute_times([&](RobotId robot) { return run.sample(robot, step).compute_time; });
      testing::expect_same_sample(branch.core->main().last_sample(), run.sample(kMainRobot, step));
      if (::testing::Test::HasFailure()) FAIL() << "the branch departs at step " << step;
      if (step % 500 == 0) branch.drain();
    }
    EXPECT_NE(run.sample(kMainRobot, 1510).disturbances, 0u) << "the push played in both";
  }
}

}  // namespace
}  // namespace psplab::live
