#include "server/live/loop_parts.hpp"

#include <gtest/gtest.h>

#include <atomic>

#include "server/live/command_json.hpp"
#include "server/live/loop_clock.hpp"
#include "server/live/scenario_start.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

/// The loop's parts for the circle scenario, driven step by step on the test's thread.
struct CoreRig : LoopParts {
  explicit CoreRig(std::size_t outbox_capacity = 1u << 12)
      : LoopParts(scenario(), testing::circle_scenario()["trajectory"], 1u << 10, outbox_capacity) {}
  static Scenario scenario() {
    json j = testing::circle_scenario();
    j["duration"] = 10;
    return parse_scenario(j, ".");
  }
  void apply(const char* text) {
    static const RobotModel model;
    LoopParts::apply(parse_command(json::parse(text), {&model, "", 0}));
  }
};

TEST(LoopCore, ACommandIsAnsweredAtTheStepBoundaryWithItsEvent) {
  CoreRig rig;
  for (int k = 0; k < 7; ++k) rig.core->step(k);
  rig.drain();
  rig.apply(R"({"op": "apply", "payload": 1.1})");
  const auto items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::change_applied);
  EXPECT_EQ(items[0].seq, rig.outbox.last_seq());
  ASSERT_TRUE(items[0].command);
  EXPECT_EQ(items[0].command->reply.step, 7);
  EXPECT_EQ(items[0].command->what, std::vector<std::string>{"payload 1.1 kg"});
  ASSERT_TRUE(items[0].command->view);
  EXPECT_EQ(items[0].command->view->conditions.payload_mass, 1.1);
  EXPECT_EQ(rig.status.step.load(), 7);
}

/// Steps until the main robot faults (at most `steps`), collecting (event, robot).
std::vector<std::pair<EventKind, RobotId>> run(CoreRig& rig, int steps) {
  std::vector<std::pair<EventKind, RobotId>> seen;
  for (int k = 0; k < steps && !rig.core->faulted(); ++k) {
    rig.core->step(k);
    for (const OutItem& item : rig.drain()) seen.emplace_back(item.kind, item.robot);
  }
  return seen;
}

TEST(LoopCore, APushOntoTheStopsIsAnnounced) {
  CoreRig rig;
  rig.apply(R"({"op": "disturbance", "channel": "platform_wrench", "profile": "step", "force": [0, 0, -1000]})");
  rig.drain();
  const auto seen = run(rig, 300);
  EXPECT_NE(std::find(seen.begin(), seen.end(), std::pair{EventKind::hard_stop, kMainRobot}), seen.end());
  EXPECT_FALSE(rig.core->faulted());
}

TEST(LoopCore, AFaultStopsTheLoopUntilReset) {
  CoreRig rig;
  rig.apply(
      R"({"op": "disturbance", "channel": "platform_wrench", "profile": "step", "force": [0, 0, -1000],
          "moment": [100, 0, 0]})");
  rig.drain();
  const auto seen = run(rig, 2000);
  EXPECT_TRUE(rig.core->faulted());
  EXPECT_NE(std::find(seen.begin(), seen.end(), std::pair{EventKind::fault, kMainRobot}), seen.end());
  EXPECT_FALSE(rig.core->step(0));
  rig.apply(R"({"op": "reset"})");
  EXPECT_FALSE(rig.core->faulted());
  EXPECT_TRUE(rig.core->step(0));
}

TEST(LoopCore, AGhostsFaultStopsThatGhostOnly) {
  CoreRig rig;
  rig.apply(R"({"op": "add_ghost", "controller": {"kind": "pid", "params": {"ki": 10000}}})");  // unstable: tilts over
  rig.apply(R"({"op": "add_ghost", "controller": {"kind": "pid"}})");
  rig.drain();
  std::shared_ptr<const SessionView> fault_view;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_TRUE(rig.core->step(k)) << "step " << k;
    for (OutItem& item : rig.drain())
      if (item.kind == EventKind::fault) {
        EXPECT_EQ(item.robot, 1);
        EXPECT_FALSE(fault_view) << "one fault event";
        fault_view = item.view;
      }
  }
  EXPECT_FALSE(rig.core->faulted());
  EXPECT_EQ(rig.core->steps(), 2000);
  ASSERT_TRUE(rig.core->robot(1) && rig.core->robot(2));
  EXPECT_TRUE(rig.core->robot(1)->fault());
  EXPECT_LT(rig.core->robot(1)->steps(), 2000);
  EXPECT_FALSE(rig.core->robot(2)->fault());
  EXPECT_EQ(rig.core->robot(2)->steps(), 2000) << "the other ghost keeps stepping";
  ASSERT_TRUE(fault_view) << "the fault event carries the view that names it";
  ASSERT_EQ(fault_view->robots.size(), 3u);
  EXPECT_EQ(fault_view->robots[0].fault, "");
  EXPECT_NE(fault_view->robots[1].fault.find("tilt"), std::string::npos) << fault_view->robots[1].fault;
  EXPECT_EQ(fault_view->robots[1].fault_step, rig.core->robot(1)->steps());
  EXPECT_GT(fault_view->robots[1].fault_time, 0.0);
  EXPECT_EQ(fault_view->robots[2].fault, "");
}

TEST(LoopCore, AnAutomaticResetResetsOnlyAFaultedSession) {
  CoreRig rig;
  for (int k = 0; k < 10; ++k) rig.core->step(k);
  rig.drain();
  rig.LoopParts::apply(Reset{true});
  auto items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].seq, 0u) << "a refusal, no event";
  EXPECT_EQ(items[0].command->reply.error.code, ErrorCode::conflict);
  EXPECT_EQ(rig.core->steps(), 10);
  rig.apply(R"({"op": "apply", "fault": [0, 1, 1]})");  // motor 1 gives no torque: the platform tilts over
  run(rig, 3000);
  ASSERT_TRUE(rig.core->faulted());
  rig.drain();
  rig.LoopParts::apply(Reset{true});
  items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::reset);
  EXPECT_TRUE(items[0].command->reply.body["auto"].get<bool>());
  EXPECT_NE(items[0].command->reply.body["fault"].get<std::string>().find("tilt"), std::string::npos);
  EXPECT_FALSE(rig.core->faulted());
  EXPECT_EQ(rig.core->steps(), 0);
  EXPECT_TRUE(rig.core->step(0));
}

TEST(LoopCore, ALoadedScenarioReplacesTheRobotsAndPlaysItsTimelineFromZero) {
  CoreRig rig;
  rig.apply(R"({"op": "add_ghost", "controller": {"kind": "smc"}})");
  for (int k = 0; k < 50; ++k) rig.core->step(k);
  rig.drain();
  json j = testing::circle_scenario();
  j["name"] = "next";
  j["title"] = "The next one";
  j["trajectory"] = {{"kind", "circle"}, {"radius", 0.02}};
  j["ghosts"] = json::parse(R"([{"controller": {"kind": "pid"}}, {"controller": {"kind": "sofnn"}}])");
  j["timeline"] = json::parse(R"([{"time": 0.0055, "payload": 1.2}])");
  auto start = std::make_shared<ScenarioStart>(prepare_start(parse_live_scenario(j, {}), j["trajectory"]));
  rig.LoopParts::apply(LoadScenario{start});
  auto items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::scenario_loaded);
  const Reply& reply = items[0].command->reply;
  EXPECT_EQ(reply.step, 0);
  EXPECT_EQ(reply.body["scenario"]["title"], "The next one");
  EXPECT_EQ(reply.body["trajectory"]["radius"], 0.02);
  ASSERT_EQ(reply.body["robots"].size(), 3u);
  EXPECT_EQ(reply.body["robots"][1]["robot"], 2) << "ghost ids are never reused";
  EXPECT_EQ(reply.body["robots"][1]["controller"]["kind"], "pid");
  EXPECT_EQ(reply.body["robots"][2]["controller"]["kind"], "sofnn");
  ASSERT_TRUE(items[0].command->view);
  EXPECT_EQ(items[0].command->view->scenario.name, "next");
  rig.LoopParts::apply(ExportScenario{});
  EXPECT_EQ(rig.drain().at(0).command->reply.body["trajectory"]["radius"], 0.02) << "exports start from it";
  // what it replaced goes back with the command, to be freed off the simulation thread
  ASSERT_TRUE(start->main && start->ghosts[0]);
  EXPECT_EQ(start->main->steps(), 50);
  EXPECT_EQ(start->ghosts[0]->controller(0).kind(), "smc");
  EXPECT_EQ(rig.core->robot(1), nullptr);
  EXPECT_EQ(rig.core->steps(), 0);
  EXPECT_EQ(rig.status.step.load(), 0);
  bool payload_event = false;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(rig.core->step(k));
    for (const OutItem& item : rig.drain())
      if (item.kind == EventKind::change_applied) {
        payload_event = true;
        EXPECT_EQ(item.step, 6);
        EXPECT_TRUE(item.command->from_timeline);
      }
    for (RobotId id : {kMainRobot, 2, 3})
      EXPECT_EQ(static_cast<bool>(rig.core->robot(id)->last_sample().disturbances & kFlagPayload), k >= 6)
          << "robot " << id << " step " << k;
  }
  EXPECT_TRUE(payload_event) << "the timeline entry applied as a change";
}

TEST(LoopCore, ALongStepRequestRunsInSlicesWithOtherCommandsBetween) {
  CoreRig rig;
  rig.apply(R"({"op": "pause"})");
  rig.apply(R"({"op": "step", "steps": 100000})");
  rig.apply(R"({"op": "step", "steps": 5})");  // a second one while the first runs: refused
  auto items = rig.drain();
  ASSERT_EQ(items.size(), 2u) << "pause and the refusal; the long request has no reply yet";
  EXPECT_EQ(items[1].command->reply.error.code, ErrorCode::conflict);
  EXPECT_TRUE(rig.core->stepping());
  int slices = 0;
  bool read_between = false;
  while (rig.core->run_step_slice(now_ns() + kStepSliceBudgetNs)) {
    ++slices;
    EXPECT_LE(rig.core->steps(), static_cast<std::int64_t>(slices) * kStepSliceSteps);
    if (slices == 3) {
      rig.drain();                               // the rules learnt so far
      rig.apply(R"({"op": "get_controller"})");  // answered between slices, at once
      items = rig.drain();
      ASSERT_EQ(items.size(), 1u);
      EXPECT_TRUE(items[0].command->reply.ok);
      EXPECT_LT(items[0].command->reply.step, 100000);
      read_between = true;
    }
  }
  std::erase_if(items = rig.drain(), [](const OutItem& item) { return !item.command; });
  EXPECT_TRUE(read_between);
  EXPECT_GE(slices, 100000 / kStepSliceSteps);
  ASSERT_EQ(items.size(), 1u);
  ASSERT_TRUE(items[0].command->state);
  EXPECT_EQ(items[0].command->state->step, 100000);
  EXPECT_EQ(items[0].command->reply.step, 100000);
}

TEST(LoopCore, ResumeCutsARunningStepRequestShort) {
  CoreRig rig;
  rig.apply(R"({"op": "pause"})");
  rig.apply(R"({"op": "step", "steps": 100000})");
  ASSERT_TRUE(rig.core->run_step_slice(now_ns() + kStepSliceBudgetNs));
  rig.drain();
  rig.apply(R"({"op": "resume"})");
  auto items = rig.drain();
  std::erase_if(items, [](const OutItem& item) { return !item.command; });
  ASSERT_EQ(items.size(), 2u);
  ASSERT_TRUE(items[0].command->state) << "the step request answers first, with the steps it ran";
  EXPECT_LT(items[0].command->state->step, 100000);
  EXPECT_EQ(items[1].kind, EventKind::resumed);
  EXPECT_FALSE(rig.core->run_step_slice(now_ns() + kStepSliceBudgetNs));
}

TEST(LoopCore, HoldsAtMostTheDocumentedNumberOfDisturbancesAndDropsFinishedOnes) {
  CoreRig rig;
  for (std::size_t k = 0; k < kMaxHeldDisturbances; ++k)
    rig.apply(R"({"op": "apply", "disturbance": {"channel": "tool_force", "profile": "step", "force": [0.01, 0, 0],
                  "duration": 0.005}})");
  rig.apply(R"({"op": "apply", "disturbance": {"channel": "tool_force", "profile": "impulse", "force": [1, 0, 0]}})");
  auto items = rig.drain();
  ASSERT_EQ(items.size(), kMaxHeldDisturbances + 1);
  const CommandError& refused = items.back().command->reply.error;
  EXPECT_EQ(refused.code, ErrorCode::conflict);
  EXPECT_EQ(refused.field, "disturbance");
  EXPECT_NE(refused.message.find("at most 256"), std::string::npos) << refused.message;
  std::size_t started = 0, ended = 0;
  for (int k = 0; k < 10; ++k) {
    rig.core->step(k);
    for (const OutItem& item : rig.drain()) {
      started += item.kind == EventKind::disturbance_started;
      ended += item.kind == EventKind::disturbance_ended;
    }
  }
  EXPECT_EQ(started, kMaxHeldDisturbances);
  EXPECT_EQ(ended, kMaxHeldDisturbances);
  EXPECT_TRUE(rig.core->main().disturbances().empty()) << "the step carries no finished disturbance";
  rig.apply(R"({"op": "apply", "disturbance": {"channel": "tool_force", "profile": "impulse", "force": [1, 0, 0]}})");
  items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_TRUE(items[0].command->reply.ok);
  EXPECT_EQ(items[0].command->first_disturbance_id, kMaxHeldDisturbances + 1);
  ASSERT_TRUE(items[0].command->view);
  EXPECT_EQ(items[0].command->view->disturbances->size(), kEndedDisturbancesKept + 1)
      << "the view lists the held one and the newest ended ones";
  EXPECT_EQ(items[0].command->view->disturbances->back().id, kMaxHeldDisturbances + 1);
}

/// A circle whose sample() throws once armed: a defect in code the step calls.
struct BrokenCircle : Trajectory {
  Circle circle;
  std::shared_ptr<std::atomic<bool>> armed = std::make_shared<std::atomic<bool>>(false);
  std::string_view kind() const override { return circle.kind(); }
  ToolSample sample(double t) const override {
    if (*armed) throw std::logic_error("broken circle at t = " + std::to_string(t));
    return circle.sample(t);
  }
  double coverage_time() const override { return circle.coverage_time(); }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<BrokenCircle>(*this); }
};

TEST(LoopCore, AnUnforeseenExceptionFaultsTheSessionWithItsMessageUntilReset) {
  CoreRig rig;
  auto broken = std::make_shared<BrokenCircle>();
  ApplyActions change;
  change.actions.push_back({});
  change.actions[0].key = "trajectory";
  change.actions[0].changes.push_back(SetTrajectory{broken, 0.0});
  rig.LoopParts::apply(change);
  rig.drain();
  ASSERT_TRUE(rig.core->step(0));
  *broken->armed = true;
  EXPECT_FALSE(rig.core->step(1)) << "the exception stops the step instead of leaving the thread";
  EXPECT_TRUE(rig.core->faulted());
  EXPECT_EQ(rig.core->main().fault(), Fault::internal_error);
  auto items = rig.drain();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].kind, EventKind::fault);
  EXPECT_NE(items[0].message.find("broken circle"), std::string::npos) << items[0].message;
  ASSERT_TRUE(items[0].view);
  EXPECT_NE(items[0].view->robots[0].fault.find("internal error"), std::string::npos);
  // a command that throws faults too, and is answered with a 500-class refusal
  *broken->armed = false;
  rig.apply(R"({"op": "reset"})");
  EXPECT_FALSE(rig.core->faulted());
  *broken->armed = true;
  rig.LoopParts::apply(change);  // its reachability check samples the broken trajectory
  items = rig.drain();
  ASSERT_FALSE(items.empty());
  const OutItem& reply = items.back();
  ASSERT_TRUE(reply.command);
  EXPECT_EQ(reply.command->reply.error.code, ErrorCode::internal);
  EXPECT_NE(reply.command->reply.error.message.find("broken circle"), std::string::npos);
  EXPECT_TRUE(rig.core->faulted());
}

TEST(LoopCore, AFullOutboxKeepsEventsInOrderThenCountsTheLostOnes) {
  CoreRig rig(2);                                         // a 2-cell queue: the overflow buffer takes the rest
  for (int k = 0; k < 4096 + 10; ++k) rig.core->step(k);  // quiet steps emit nothing…
  std::size_t sent = 0;
  for (int k = 0; k < 4200; ++k) {  // …pauses do, one event each
    rig.apply(R"({"op": "pause"})");
    ++sent;
  }
  EXPECT_GT(rig.counters.snapshot().events_lost, 0u);
  std::uint64_t last = 0;
  std::size_t received = 0;
  for (;;) {
    rig.outbox.flush();
    auto items = rig.drain();
    if (items.empty()) break;
    for (const OutItem& item : items) {
      if (item.seq == 0) continue;
      EXPECT_EQ(item.seq, last + 1);
      last = item.seq;
      ++received;
    }
  }
  EXPECT_LT(received, sent);
  // the next event tells how many were lost
  rig.apply(R"({"op": "resume"})");
  rig.outbox.flush();
  const auto items = rig.drain();
  ASSERT_FALSE(items.empty());
  EXPECT_EQ(items[0].kind, EventKind::events_lost);
  EXPECT_EQ(items[0].id, rig.counters.snapshot().events_lost);
}

}  // namespace
}  // namespace psplab::live
