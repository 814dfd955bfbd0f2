#include "server/live/live_session.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <mutex>
#include <thread>

#include "server/batch/ghost_runs.hpp"
#include "server/batch/scenario_run.hpp"
#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"
#include "server/live/live_json.hpp"
#include "server/live/loop_group.hpp"
#include "server/live/scenario_start.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;
using testing::command;
using testing::ok;

std::vector<StampedSample> samples_of(const LiveSession& s, RobotId robot, std::int64_t since = 0) {
  std::vector<StampedSample> out;
  s.copy_since(robot, since, out);
  return out;
}

TEST(LiveSession, StartsPausedAndStepsOnRequest) {
  LiveSession s(testing::paused_config());
  s.start();
  EXPECT_TRUE(s.state().paused);
  EXPECT_EQ(s.state().step, 0);
  const Reply r = ok(s, StepN{25});
  EXPECT_EQ(r.step, 25);
  EXPECT_EQ(r.body["step"], 25);
  EXPECT_EQ(r.body["robots"][0]["sample"]["step"], 24);  // the last recorded sample
  EXPECT_EQ(s.state().step, 25);
  const auto samples = samples_of(s, kMainRobot);
  ASSERT_EQ(samples.size(), 25u);
  for (std::size_t k = 0; k < samples.size(); ++k) EXPECT_EQ(samples[k].sample.step, static_cast<std::int64_t>(k));
  EXPECT_GT(samples.back().wall_ns, 0);
  EXPECT_EQ(samples_of(s, kMainRobot, 20).size(), 5u);
}

TEST(LiveSession, StepsOnlyWhilePaused) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, Resume{});
  const Reply r = s.call(StepN{1});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error.code, ErrorCode::conflict);
  ok(s, Pause{});
  const std::int64_t at = s.state().step;
  EXPECT_GT(at, 0);  // it ran, as fast as possible, between resume and pause
  EXPECT_EQ(s.state().step, at);
  EXPECT_EQ(ok(s, StepN{3}).step, at + 3);
}

TEST(LiveSession, ChangesApplyAtAStepBoundaryAndAreNamed) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{10});
  const Reply r = ok(s, command(s, R"({"op": "apply", "payload": 1.5})"));
  EXPECT_EQ(r.step, 10);
  EXPECT_DOUBLE_EQ(r.time, 10 * 1e-3);
  ASSERT_NE(r.event_seq, 0u);
  ok(s, StepN{5});
  const auto samples = samples_of(s, kMainRobot);
  ASSERT_EQ(samples.size(), 15u);
  EXPECT_FALSE(samples[9].sample.disturbances & kFlagPayload);
  EXPECT_TRUE(samples[10].sample.disturbances & kFlagPayload);
  const EventBatch events = s.events_since(r.event_seq, 1);
  ASSERT_EQ(events.events.size(), 1u);
  const Event& e = events.events[0];
  EXPECT_EQ(e.kind, EventKind::change_applied);
  EXPECT_EQ(e.step, 10);
  EXPECT_EQ(e.data["actions"][0]["payload"], 1.5);
  EXPECT_NE(e.description.find("payload 1.5"), std::string::npos) << e.description;
  EXPECT_EQ(s.view()->conditions.payload_mass, 1.5);
}

TEST(LiveSession, ARefusedChangeLeavesEveryRobotAsItWas) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, AddGhost{"pid", {}});
  // valid on main (dgfnc) but the second param is refused: nothing is applied
  const Reply r = s.call(command(s, R"({"op": "controller", "params": {"k1": 20, "r_max": 0}})"));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error.code, ErrorCode::invalid);
  EXPECT_EQ(r.error.field, "params.r_max") << "the path in the command's body";
  const auto& params = s.view()->robots[0].controller.params[0];
  for (const auto& [name, value] : params)
    if (name == "k1") {
      EXPECT_NE(value, 20);
    }
  const Reply gone = s.call(command(s, R"({"op": "remove_disturbance", "id": 4})"));
  EXPECT_EQ(gone.error.code, ErrorCode::not_found);
  EXPECT_EQ(s.call(GetController{9}).error.code, ErrorCode::not_found);
}

TEST(LiveSession, AFullQueueRefusesAtOnce) {
  LiveConfig c = testing::paused_config();
  c.command_capacity = 4;
  LiveSession s(c);
  EXPECT_EQ(s.submit(Pause{}, {}), SubmitStatus::stopped);  // not started
  s.start();
  // Hold the worker in the first reply's handler: the outbox fills, the simulation thread stops
  // taking commands (it never blocks on the worker), and then the queue fills.
  std::atomic<bool> release{false};
  ASSERT_EQ(s.submit(Pause{}, [&](const Reply&) { release.wait(false); }), SubmitStatus::accepted);
  int accepted = 0;
  SubmitStatus st = SubmitStatus::accepted;
  while (accepted < 100000 && (st = s.submit(Pause{}, {})) == SubmitStatus::accepted) ++accepted;
  EXPECT_EQ(st, SubmitStatus::busy);
  EXPECT_GE(accepted, 3);  // at least the queue's capacity, less the first if still queued
  EXPECT_EQ(s.metrics().refused_busy, 1u);
  release = true;
  release.notify_one();
  s.stop();
  EXPECT_EQ(s.submit(Pause{}, {}), SubmitStatus::stopped);
}

TEST(LiveSession, AHandlerThatThrowsIsLoggedAndTheSessionGoesOn) {
  LiveConfig c = testing::paused_config();
  std::mutex log_mutex;
  std::vector<std::string> lines;
  c.log = [&](const std::string& line) {
    const std::lock_guard lock(log_mutex);
    lines.push_back(line);
  };
  LiveSession s(c);
  s.set_event_handler([](const Event&) { throw std::runtime_error("subscriber bug"); });
  s.start();
  ok(s, Pause{});  // its event's handler throws; the reply still arrives
  s.submit(Pause{}, [](const Reply&) { throw std::runtime_error("reply handler bug"); });
  EXPECT_EQ(ok(s, StepN{3}).step, 3) << "the worker is still running";
  s.stop();
  const std::lock_guard lock(log_mutex);
  const auto logged = [&](const char* text) {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(text) != l.npos; });
  };
  EXPECT_TRUE(logged("the event handler failed on paused: subscriber bug"));
  EXPECT_TRUE(logged("internal error handling the reply to pause: reply handler bug"));
}

TEST(LiveSession, ResetStartsOverAndMatchesAFreshSession) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, command(s, R"({"op": "apply", "payload": 2, "noise": {"angle_std": 1e-4}})"));
  ok(s, StepN{40});
  ok(s, Reset{});
  EXPECT_EQ(s.state().step, 0);
  EXPECT_TRUE(samples_of(s, kMainRobot).empty());
  ok(s, StepN{40});
  LiveSession fresh(testing::paused_config());
  fresh.start();
  ok(fresh, StepN{40});
  const auto a = samples_of(s, kMainRobot), b = samples_of(fresh, kMainRobot);
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(b.size(), 40u);
  for (std::size_t k = 0; k < a.size(); ++k) testing::expect_same_sample(a[k].sample, b[k].sample);
}

TEST(LiveSession, SpeedIsSetAndAnnounced) {
  LiveSession s(testing::paused_config());
  s.start();
  const Reply r = ok(s, SetSpeed{2.0});
  EXPECT_EQ(s.state().speed, 2.0);
  const EventBatch b = s.events_since(r.event_seq, 1);
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_EQ(b.events[0].kind, EventKind::speed_changed);
  EXPECT_EQ(b.events[0].data["speed"], 2.0);
  ok(s, SetSpeed{kUnlimitedSpeed});
  EXPECT_EQ(state_json(s.state())["speed"], "max");
  EXPECT_EQ(s.call(SetSpeed{50}).error.code, ErrorCode::invalid);
}

TEST(LiveSession, AGhostWithTheSameControllerIsBitIdentical) {
  LiveSession s(testing::paused_config());
  s.start();
  const Reply g = ok(s, AddGhost{"dgfnc", {}});
  const RobotId ghost = g.body["robot"];
  EXPECT_EQ(ghost, 1);
  ok(s, StepN{200});
  ok(s, command(s,
                R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse", "force": [5, 0, 0],
             "duration": 0.02})"));
  ok(s, StepN{300});
  const auto a = samples_of(s, kMainRobot), b = samples_of(s, ghost);
  ASSERT_EQ(a.size(), 500u);
  ASSERT_EQ(b.size(), 500u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b[k].robot, ghost);
    testing::expect_same_sample(a[k].sample, b[k].sample);
  }
}

TEST(LiveSession, APidGhostDiffersOnlyInController) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{100});
  const RobotId ghost =
      ok(s, command(s, R"({"op": "add_ghost", "controller": {"kind": "pid", "params": {"kp": 0.2}}})")).body["robot"];
  ok(s, command(s, R"({"op": "apply", "payload": 1.0})"));
  ok(s, StepN{100});
  const auto a = samples_of(s, kMainRobot, 100), b = samples_of(s, ghost);
  ASSERT_EQ(a.size(), 100u);
  ASSERT_EQ(b.size(), 100u);
  EXPECT_EQ(b[0].sample.step, 100);
  bool torque_differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].sample.step, b[k].sample.step);
    EXPECT_EQ(a[k].sample.time, b[k].sample.time);
    EXPECT_EQ(a[k].sample.tool_desired, b[k].sample.tool_desired);
    EXPECT_EQ(a[k].sample.disturbances, b[k].sample.disturbances);  // the payload reached both
    torque_differs = torque_differs || a[k].sample.torque != b[k].sample.torque;
  }
  EXPECT_TRUE(torque_differs);
  EXPECT_EQ(ok(s, GetController{ghost}).body["kind"], "pid");
  EXPECT_EQ(ok(s, GetController{ghost}).body["params"][2]["kp"], 0.2);
  // a controller change aimed at the ghost leaves the main robot alone
  ok(s, command(s, R"({"op": "controller", "params": {"kp": 0.3}, "robot": 1})"));
  EXPECT_EQ(ok(s, GetController{ghost}).body["params"][0]["kp"], 0.3);
  EXPECT_EQ(ok(s, GetController{kMainRobot}).body["kind"], "dgfnc");
}

TEST(LiveSession, AtMostThreeGhostsAndRemovalFreesTheSlot) {
  LiveSession s(testing::paused_config());
  s.start();
  for (int k = 0; k < kMaxGhosts; ++k) ok(s, AddGhost{"pid", {}});
  EXPECT_EQ(s.call(AddGhost{"pid", {}}).error.code, ErrorCode::conflict);
  ok(s, RemoveGhost{2});
  EXPECT_EQ(s.call(RemoveGhost{2}).error.code, ErrorCode::not_found);
  EXPECT_EQ(ok(s, AddGhost{"smc", {}}).body["robot"], 4);  // ids are never reused
  ok(s, StepN{3});
  EXPECT_TRUE(samples_of(s, 2).empty());
  EXPECT_EQ(samples_of(s, 4).size(), 3u);
  EXPECT_EQ(s.state().robots.size(), 4u);
  EXPECT_EQ(s.view()->robots.size(), 4u);
}

TEST(LiveSession, DisturbancesHaveIdsAndStartAndEndEvents) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{5});
  const Reply add =
      ok(s, command(s,
                    R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse", "force": [1, 0, 0],
              "duration": 0.003})"));
  EXPECT_EQ(add.body["disturbance_ids"], json::array({1}));
  const Reply second = ok(
      s, command(s, R"({"op": "disturbance", "channel": "motor_torque", "profile": "step", "torque": [0.01, 0, 0]})"));
  EXPECT_EQ(second.body["disturbance_ids"], json::array({2}));
  ok(s, StepN{10});
  ok(s, command(s, R"({"op": "remove_disturbance", "id": 2})"));
  const auto view = s.view();
  ASSERT_EQ(view->disturbances->size(), 2u);
  EXPECT_FALSE((*view->disturbances)[0].removed);
  EXPECT_DOUBLE_EQ((*view->disturbances)[0].end, 0.008);
  EXPECT_TRUE((*view->disturbances)[1].removed);
  std::vector<std::pair<EventKind, std::int64_t>> seen;
  for (const Event& e : s.events_since(1).events)
    if (e.kind == EventKind::disturbance_started || e.kind == EventKind::disturbance_ended)
      seen.emplace_back(e.kind, e.step);
  const std::vector<std::pair<EventKind, std::int64_t>> expected = {
      {EventKind::disturbance_started, 5}, {EventKind::disturbance_started, 5}, {EventKind::disturbance_ended, 8}};
  EXPECT_EQ(seen, expected);
}

TEST(LiveSession, EventsAreNumberedWithoutGapsAndALateReaderLearnsWhatItMissed) {
  LiveConfig c = testing::paused_config();
  c.event_log_capacity = 4;
  std::vector<std::uint64_t> handled;
  LiveSession s(c);
  s.set_event_handler([&](const Event& e) { handled.push_back(e.seq); });
  s.start();
  for (int k = 0; k < 6; ++k) ok(s, k % 2 ? Command{Pause{}} : Command{Resume{}});
  ok(s, Pause{});
  ASSERT_GE(s.last_event_seq(), 7u);
  const EventBatch b = s.events_since(1);
  EXPECT_EQ(b.missed, s.last_event_seq() - 4);
  ASSERT_EQ(b.events.size(), 4u);
  for (std::size_t k = 1; k < b.events.size(); ++k) EXPECT_EQ(b.events[k].seq, b.events[k - 1].seq + 1);
  EXPECT_EQ(b.next_seq, s.last_event_seq() + 1);
  s.stop();
  ASSERT_EQ(handled.size(), s.last_event_seq());
  for (std::size_t k = 0; k < handled.size(); ++k) EXPECT_EQ(handled[k], k + 1);
}

TEST(LiveSession, SnapshotRoundTripsTheRules) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{400});
  const json snapshot = ok(s, ExportSnapshot{}).body;
  const json rules = ok(s, GetRules{}).body;
  ASSERT_EQ(rules.size(), 3u);
  EXPECT_EQ(rules[0]["rules"].size(), snapshot[0]["rules"].size());
  EXPECT_TRUE(rules[0]["rules"][0].contains("firing"));
  ok(s, Reset{});
  ok(s, parse_command("snapshot", snapshot, s.action_context()));
  EXPECT_EQ(ok(s, ExportSnapshot{}).body, snapshot);
}

TEST(LiveSession, ScenarioTimelineEntriesAreAppliedAsCommands) {
  json scenario = testing::circle_scenario();
  scenario["timeline"] = json::parse(R"([{"time": 0.0105, "payload": 1.2}])");
  LiveSession s(testing::paused_config(scenario));
  s.start();
  ok(s, StepN{20});
  const auto samples = samples_of(s, kMainRobot);
  EXPECT_FALSE(samples[10].sample.disturbances & kFlagPayload);
  EXPECT_TRUE(samples[11].sample.disturbances & kFlagPayload);
  bool logged = false;
  for (const Event& e : s.events_since(1).events)
    logged = logged || (e.kind == EventKind::change_applied && e.step == 11);
  EXPECT_TRUE(logged);
}

TEST(LiveSession, SaysWhetherItGotRealTimePriority) {
  LiveConfig c = testing::paused_config();
  c.realtime_priority = true;
  std::vector<std::string> lines;
  c.log = [&](const std::string& line) { lines.push_back(line); };
  LiveSession s(c);
  s.start();
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("SCHED_FIFO"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("not allowed") == std::string::npos, s.metrics().realtime_priority) << lines[0];
}

TEST(LiveSession, RealTimeStepsAreTimedAgainstDeadlines) {
  LiveConfig c = testing::paused_config();
  c.speed = kMaxSpeed;  // 10 kHz deadlines: 20 steps take about 2 ms
  LiveSession s(c);
  s.start();
  ok(s, Resume{});
  ASSERT_TRUE(testing::reaches_step(s, 20));
  ok(s, Pause{});
  const LoopMetrics m = s.metrics();
  EXPECT_GE(m.jitter.count * kCatchUpSteps, 20u);  // one wake-up per real-time step, or per catch-up of a few
  EXPECT_GE(m.compute.count, 20u);
  EXPECT_EQ(m.steps, static_cast<std::uint64_t>(s.state().step));
}

TEST(LiveSession, BadStartConfigurationIsAnInputError) {
  LiveConfig c = testing::paused_config(
      json::parse(R"({"trajectory": {"kind": "circle", "radius": 5}, "controller": {"kind": "dgfnc"}})"));
  EXPECT_THROW(LiveSession{c}, InputError);
  c = testing::paused_config();
  c.speed = 20;
  EXPECT_THROW(LiveSession{c}, InputError);
}

// --- session export --------------------------------------------------------------------------

/// Runs the exported scenario headless and compares every main-robot sample bit for bit.
void expect_replay_matches(const json& exported, const std::vector<StampedSample>& live) {
  const Scenario scenario = parse_scenario(exported, ".");
  Simulation sim = make_simulation(scenario);
  const auto steps = static_cast<std::size_t>(std::llround(scenario.duration / scenario.simulation.control_period));
  ASSERT_EQ(steps, live.size());
  for (std::size_t k = 0; k < live.size(); ++k) {
    ASSERT_TRUE(sim.step()) << "replay stopped at step " << k;
    testing::expect_same_sample(sim.last_sample(), live[k].sample);
    if (::testing::Test::HasFailure()) FAIL() << "first difference at step " << k;
  }
}

TEST(LiveSession, TheExportedSessionReplaysBitIdentically) {
  LiveSession s(testing::paused_config());
  s.start();
  const char* changes[] = {
      R"({"op": "apply", "payload": 1.0})",
      R"({"op": "disturbance", "channel": "tool_force", "profile": "impulse", "force": [4, -2, 1], "duration": 0.03})",
      R"({"op": "controller", "params": {"k1": 30}, "joint": 1})",
      R"({"op": "trajectory", "kind": "circle", "radius": 0.02, "period": 3})",
      R"({"op": "disturbance", "channel": "motor_torque", "profile": "step", "torque": [0.01, 0, -0.01]})",
      R"({"op": "apply", "noise": {"angle_std": 1e-5, "rate_std": 1e-4}, "friction": {"viscous": 2e-4,
          "coulomb": 0.004}})",
      R"({"op": "remove_disturbance", "id": 2})",
      R"({"op": "apply", "fault": [1, 0.95, 1]})",
      R"({"op": "controller", "kind": "pid", "params": {"kp": 0.25}})",
      R"({"op": "controller", "params": {"kd": 0.006}, "joint": 2})",
  };
  const std::int64_t gaps[] = {37, 120, 55, 200, 81, 150, 99, 60, 123, 70, 91};
  ok(s, StepN{gaps[0]});
  for (std::size_t k = 0; k < std::size(changes); ++k) {
    ok(s, command(s, changes[k]));
    ok(s, StepN{gaps[k + 1]});
  }
  const json exported = ok(s, ExportScenario{}).body;
  EXPECT_EQ(exported["timeline"].size(),
            3u + std::size(changes) + 1);  // 3 joints' params + changes (noise+friction: 2 entries)
  expect_replay_matches(exported, samples_of(s, kMainRobot));
}

TEST(LiveSession, ExportStartsAtTheLastResetAndKeepsTheWarmStart) {
  json scenario = testing::circle_scenario();
  scenario["warm_start"] = {{"learn_for", 0.3}};
  LiveSession s(testing::paused_config(scenario));
  s.start();
  ok(s, command(s, R"({"op": "controller", "params": {"k2": 150}})"));
  ok(s, StepN{300});
  ok(s, command(s, R"({"op": "trajectory", "kind": "point", "position": [0.0, 0.01, 0.4]})"));
  ok(s, StepN{100});
  ok(s, Reset{});  // back to the start of the point trajectory, with the k2 and the warm-start rules
  ok(s, command(s, R"({"op": "apply", "payload": 0.8})"));
  ok(s, StepN{250});
  const json exported = ok(s, ExportScenario{}).body;
  EXPECT_EQ(exported["trajectory"]["kind"], "point");
  bool has_rules = false;
  for (const json& e : exported["timeline"]) has_rules = has_rules || e.contains("rules");
  EXPECT_TRUE(has_rules);
  expect_replay_matches(exported, samples_of(s, kMainRobot));
}

TEST(LiveSession, APostedScenarioResetsTheSessionIntoItAndItsExportReplaysIt) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, command(s, R"({"op": "add_ghost", "controller": {"kind": "smc"}})"));
  ok(s, StepN{120});
  json posted = testing::circle_scenario();
  posted["name"] = "posted";
  posted["description"] = "a payload step at 0.05 s";
  posted["warm_start"] = {{"learn_for", 0.2}};
  posted["timeline"] = json::parse(R"([{"time": 0.05, "payload": 1.1}])");
  posted["ghosts"] = json::parse(R"([{"controller": {"kind": "pid"}}])");
  const Reply r = ok(s, LoadScenario{s.prepare_scenario(posted)});
  EXPECT_EQ(r.step, 0);
  EXPECT_EQ(s.state().step, 0);
  EXPECT_EQ(s.view()->scenario.description, "a payload step at 0.05 s");
  ASSERT_EQ(s.view()->robots.size(), 2u);
  EXPECT_EQ(s.view()->robots[1].robot, 2);
  EXPECT_EQ(s.view()->robots[1].controller.kind, "pid");
  const json config = config_json(s);
  EXPECT_EQ(config["scenario"]["name"], "posted");
  EXPECT_EQ(config["robots"].size(), 2u);
  const auto events = s.events_since(1).events;
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, EventKind::scenario_loaded);
  EXPECT_EQ(events.back().seq, r.event_seq);
  EXPECT_EQ(events.back().data["scenario"]["name"], "posted");
  ok(s, StepN{200});
  bool timeline_change = false;
  for (const Event& e : s.events_since(r.event_seq).events)
    timeline_change =
        timeline_change || (e.kind == EventKind::change_applied && e.step == 50 && e.data["timeline"] == true);
  EXPECT_TRUE(timeline_change) << "the posted timeline plays from t = 0";
  EXPECT_GT(samples_of(s, kMainRobot).front().sample.rules[0], 0) << "warm-started: rules from step 0";
  expect_replay_matches(ok(s, ExportScenario{}).body, samples_of(s, kMainRobot));
}

TEST(LiveSession, AScenarioGhostStepsAsPsplabRunRunsIt) {
  const Scenario file = load_scenario(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/dgfnc-vs-pid.json");
  json j;
  std::ifstream(std::string(PSPLAB_SOURCE_DIR) + "/assets/scenarios/dgfnc-vs-pid.json") >> j;
  j["simulation"] = {{"loop_timing", "modelled"}};
  LiveSession s(testing::paused_config(j));
  s.start();
  ok(s, StepN{3200});  // through the push at 3 s
  const auto live = samples_of(s, 1);
  ASSERT_EQ(live.size(), 3200u);
  Simulation headless = make_simulation(ghost_scenario(file, 0));
  for (std::size_t k = 0; k < live.size(); ++k) {
    ASSERT_TRUE(headless.step());
    testing::expect_same_sample(headless.last_sample(), live[k].sample);
    if (::testing::Test::HasFailure()) FAIL() << "first difference at step " << k;
  }
  EXPECT_TRUE(live[3010].sample.disturbances & kFlagToolForce) << "the push reached the ghost";
}

TEST(LiveSession, AGhostsFaultIsInItsViewAndStateWhileTheMainRobotRuns) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, command(s, R"({"op": "add_ghost", "controller": {"kind": "pid", "params": {"ki": 10000}}})"));
  ok(s, command(s, R"({"op": "add_ghost", "controller": {"kind": "dgfnc"}})"));
  ok(s, StepN{1500});
  const SessionState state = s.state();
  EXPECT_FALSE(state.faulted);
  EXPECT_EQ(state.step, 1500);
  ASSERT_EQ(state.robots.size(), 3u);
  EXPECT_FALSE(state.robots[0].faulted);
  EXPECT_TRUE(state.robots[1].faulted);
  EXPECT_FALSE(state.robots[2].faulted);
  EXPECT_EQ(state.robots[2].latest->sample.step, 1499) << "the other ghost keeps stepping";
  const json faults = config_json(s)["robots"];
  EXPECT_TRUE(faults[0]["fault"].is_null());
  EXPECT_NE(faults[1]["fault"]["text"].get<std::string>().find("tilt"), std::string::npos);
  EXPECT_GT(faults[1]["fault"]["time"].get<double>(), 0.0);
  EXPECT_TRUE(faults[2]["fault"].is_null());
  const auto events = s.events_since(1).events;
  const auto fault =
      std::find_if(events.begin(), events.end(), [](const Event& e) { return e.kind == EventKind::fault; });
  ASSERT_NE(fault, events.end());
  EXPECT_EQ(fault->data["robot"], 1);
  EXPECT_EQ(fault->data["text"], faults[1]["fault"]["text"]);
  ok(s, Reset{});
  EXPECT_TRUE(config_json(s)["robots"][1]["fault"].is_null()) << "a reset clears it";
}

TEST(LiveSession, AMainRobotsFaultIsOneTruthInStateAndView) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, command(s, R"({"op": "apply", "fault": [0, 1, 1]})"));
  ok(s, StepN{5000});  // stops at the fault
  const SessionState state = s.state();
  EXPECT_TRUE(state.faulted);
  ASSERT_EQ(state.robots.size(), 1u);
  EXPECT_TRUE(state.robots[0].faulted);
  EXPECT_FALSE(config_json(s)["robots"][0]["fault"].is_null());
  ok(s, Reset{});
  EXPECT_FALSE(s.state().faulted);
  EXPECT_FALSE(s.state().robots[0].faulted);
  EXPECT_TRUE(config_json(s)["robots"][0]["fault"].is_null());
}

TEST(LiveSession, GainsThatOverflowTheLawFaultTheRobotAndPublishNoNonFiniteNumber) {
  LiveSession s(testing::paused_config());
  s.start();
  ok(s, StepN{50});
  ok(s, command(s, R"({"op": "apply", "controller": {"params": {"h": 1e-308, "D1": 10}}})"));
  ok(s, StepN{1000});
  const SessionState state = s.state();
  EXPECT_TRUE(state.faulted);
  EXPECT_NE(config_json(s)["robots"][0]["fault"]["text"].get<std::string>().find("non-finite"), std::string::npos);
  std::vector<StampedSample> samples;
  s.copy_since(kMainRobot, 0, samples, 100000);
  ASSERT_FALSE(samples.empty());
  for (const StampedSample& x : samples)
    for (const Vec3* v : {&x.sample.torque, &x.sample.u_fnn, &x.sample.u_smc, &x.sample.surface})
      ASSERT_TRUE(v->allFinite()) << "step " << x.sample.step << ": " << v->transpose();
}

TEST(LiveSession, ResetsItselfAfterAFaultWhenAskedTo) {
  LiveConfig c = testing::paused_config();
  c.auto_reset = 0.05;
  std::vector<Event> seen;
  std::mutex mutex;
  LiveSession s(c);
  s.set_event_handler([&](const Event& e) {
    const std::lock_guard lock(mutex);
    seen.push_back(e);
  });
  s.start();
  ok(s, command(s, R"({"op": "apply", "fault": [0, 1, 1]})"));
  ok(s, StepN{5000});  // stops at the fault
  const auto auto_reset = [&] {
    const std::lock_guard lock(mutex);
    return std::find_if(seen.begin(), seen.end(), [](const Event& e) { return e.kind == EventKind::reset; }) !=
           seen.end();
  };
  for (int k = 0; k < 500 && !auto_reset(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(auto_reset()) << "no reset within 5 s";
  std::vector<Event> events;
  {
    const std::lock_guard lock(mutex);
    events = seen;
  }
  const auto fault =
      std::find_if(events.begin(), events.end(), [](const Event& e) { return e.kind == EventKind::fault; });
  const auto reset =
      std::find_if(events.begin(), events.end(), [](const Event& e) { return e.kind == EventKind::reset; });
  ASSERT_LT(fault, reset);
  EXPECT_EQ(reset->data["auto"], true);
  EXPECT_EQ(reset->data["fault"], fault->data["text"]);
  EXPECT_EQ(reset->description, "auto reset after fault (" + fault->data["text"].get<std::string>() + ")");
  EXPECT_FALSE(s.state().faulted);
  EXPECT_EQ(s.state().step, 0);
  EXPECT_EQ(s.call(StepN{10}).step, 10) << "steps again: the fault factor went with the reset";
}

}  // namespace
}  // namespace psplab::live
