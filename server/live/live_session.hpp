#pragma once
// A live simulation session: the main robot plus up to kMaxGhosts comparison robots stepped in
// lockstep by a real-time thread, driven by typed commands (command.hpp) and read lock-free.
// No networking: the HTTP/WebSocket layer (server/net/) sits on this API.
//
// Threads:
//   * the simulation thread (real time, a LoopGroup's: its own, or one shared with other sessions,
//     loop_group.hpp): steps every robot once per control period against absolute deadlines
//     (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC; deadline spacing control_period / speed),
//     asks for SCHED_FIFO and logs when it is refused. It never waits on a
//     lock, does no I/O and allocates nothing in steady state, nor for a gain, a condition, a push
//     or a pause: a command leaves a fixed-size snapshot of the robots, and the worker writes the
//     view, the descriptions and the reply from it (session_book.hpp). Commands reach it through a bounded
//     lock-free queue and are applied at a step boundary; samples leave through per-robot
//     SampleRings, replies and events through bounded lock-free queues.
//   * the worker thread (not real time): turns the simulation thread's output into Replies and
//     Events, keeps the event log, and runs the handlers given to submit() and set_event_handler().
//     Handlers must be quick (post to a strand and return): they delay every later reply and event.
//   * any number of client threads: submit(), state(), copy_since(), view(), events_since(),
//     metrics() are safe from any thread at any time between start() and destruction.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "server/live/command.hpp"
#include "server/live/event.hpp"
#include "server/live/loop_metrics.hpp"
#include "server/live/sample_ring.hpp"

namespace psplab::live {

class LoopGroup;
struct PastRange;      // session_past.hpp
struct ScenarioStart;  // scenario_start.hpp

/// How a session starts and runs.
struct LiveConfig {
  /// The start configuration in the scenario format `psplab run` reads (robot, simulation,
  /// trajectory, controller, warm_start, timeline, ghosts; duration and output are ignored). Timeline
  /// entries are applied as commands to all robots at their time, once (not again after a reset).
  nlohmann::json scenario;
  std::filesystem::path base_dir = ".";  ///< resolves relative files in `scenario` (rules_file)
  /// Overrides scenario.simulation.loop_timing; the server passes `measured` unless asked for
  /// `modelled` (bit-reproducible sessions).
  std::optional<LoopTiming> loop_timing;
  double speed = 1.0;                         ///< initial speed: [kMinSpeed, kMaxSpeed] or kUnlimitedSpeed
  bool start_paused = false;                  ///< start() leaves the session paused at step 0
  std::size_t sample_capacity = 1u << 16;     ///< samples kept of the main robot (power of two), allocated up front
  std::size_t ghost_sample_capacity = 0;      ///< … of each ghost slot (power of two; 0: as sample_capacity)
  std::size_t command_capacity = 256;         ///< queued commands before submit() answers busy
  std::size_t event_log_capacity = 1u << 14;  ///< events kept for events_since()
  /// The thread that steps this session, shared with other sessions (it must outlive the session;
  /// its own settings then replace realtime_priority and spin_ns). Null: a thread of its own.
  LoopGroup* group = nullptr;
  bool realtime_priority = true;  ///< try SCHED_FIFO for the simulation thread
  /// Sleep-then-spin: the simulation thread sleeps until this long before a deadline, then polls
  /// the clock [ns] (0: sleeps to the deadline). Costs up to spin_ns per period of CPU.
  std::int64_t spin_ns = 0;
  /// Pins the simulation thread (of its own) to this CPU and the worker to the others (-1: no pinning).
  int loop_cpu = -1;
  /// One log line (start, stop, refused SCHED_FIFO, …); called from non-real-time threads. May be empty.
  std::function<void(const std::string&)> log;
  /// [s] of wall-clock time after a fault of the main robot until the session resets itself (a
  /// `reset` event with data.auto = true), for an unattended screen; 0 = never (the default).
  double auto_reset = 0;
};

/// Where a submitted command went.
enum class SubmitStatus {
  accepted,  ///< queued: the handler will be called exactly once, on the worker thread
  busy,      ///< the command queue is full (the handler is not called): answer 429/503
  stopped,   ///< the session is not running (the handler is not called): answer 503
};

/// Runs on the worker thread with the answer to one command.
using ReplyHandler = std::function<void(const Reply&)>;
/// Runs on the worker thread for every event, in sequence order, after it entered the event log.
using EventHandler = std::function<void(const Event&)>;

/// One robot as state() reports it.
struct RobotStatus {
  RobotId robot = kMainRobot;
  std::optional<StampedSample> latest;  ///< newest sample of the current run (none before the first step)
  bool faulted = false;                 ///< stopped by a fault (state stays at the last good step)
};

/// The session's state now (lock-free read).
struct SessionState {
  std::int64_t step = 0;  ///< steps since the start or the last reset (= main robot's Simulation::steps())
  double time = 0;        ///< simulated time [s] = step · control_period
  bool paused = false;
  double speed = 1.0;               ///< factor, or kUnlimitedSpeed
  bool faulted = false;             ///< the main robot stopped on a fault (the loop stops until reset)
  std::vector<RobotStatus> robots;  ///< main first, then the ghosts by id
};

/// The controller of one robot: kind and every parameter's value per joint, in table order.
struct ControllerView {
  std::string kind;
  std::array<std::vector<std::pair<std::string, double>>, 3> params;
};

/// One robot of view().
struct RobotView {
  RobotId robot = kMainRobot;
  ControllerView controller;
  std::string fault;            ///< "" while running, else what stopped it ("state left the workspace: …")
  std::int64_t fault_step = 0;  ///< with a fault: the robot's step count when it stopped
  double fault_time = 0;        ///< with a fault: its simulated time then [s]
};

/// Which scenario the session runs: its file's name, title and description ("" when it has none).
struct ScenarioInfo {
  std::string name;
  std::string title;
  std::string description;
};

/// One disturbance added since the start or the last reset.
struct DisturbanceView {
  std::uint64_t id = 0;  ///< the engine's id (1, 2, … since the start or reset)
  nlohmann::json value;  ///< the disturbance object as given
  double start = 0;      ///< [s] simulated time it started (the step it was applied)
  double end = 0;        ///< [s] start + duration (+inf for endless step/sine); the removal time if removed
  bool removed = false;  ///< removed by remove_disturbance or clear_disturbances
};

/// The session's configuration as of the last command (immutable snapshot, published by the worker).
struct SessionView {
  std::uint64_t version = 0;  ///< increases with every published view
  /// The current trajectory object (as given); shared with the views before it while unchanged.
  std::shared_ptr<const nlohmann::json> trajectory;
  std::vector<RobotView> robots;  ///< main first, then the ghosts by id
  /// Shared with the views before it while unchanged.
  std::shared_ptr<const std::vector<DisturbanceView>> disturbances;
  PlantConditions conditions;   ///< payload, friction, fault factors, noise now
  ScenarioInfo scenario;        ///< the scenario started with or loaded last
  SimulationConfig simulation;  ///< its simulation settings (the control period never changes)
};

class LiveSession {
 public:
  /// Parses and builds everything (robots, rings, queues; allocation happens here); does not start
  /// the threads. Throws InputError for a bad scenario or setting, naming the field.
  explicit LiveSession(LiveConfig config);
  /// A session that starts from `start` (the robots of another session, copied by a Fork command,
  /// at their step) instead of config.scenario's start; config.scenario still gives the robot, the
  /// settings and what a posted scenario is held to. Its export starts at that step.
  LiveSession(LiveConfig config, ScenarioStart start);
  /// stop(), then frees everything.
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// Starts the worker thread and the simulation (on the group's thread, or on a thread of its own).
  /// Call once. Throws std::length_error when the group is full.
  void start();
  /// Stops both threads and joins them; commands still queued are answered with ErrorCode::stopped.
  /// Idempotent; no handler runs after it returns.
  void stop();

  /// Queues a command for the next step boundary. Never blocks: a full queue answers busy at once;
  /// before start() and after stop() it answers stopped.
  SubmitStatus submit(Command command, ReplyHandler on_reply);
  /// submit() and wait for the reply (for tests and tools, never on a network thread). A busy or
  /// stopped submit, or no reply within `timeout`, comes back as a refusal with that code.
  Reply call(Command command, std::chrono::milliseconds timeout = std::chrono::seconds(10));

  /// Sets the handler for events; call before start().
  void set_event_handler(EventHandler handler);

  /// Parses a scenario posted to this session (POST /api/v1/session/scenario) and builds its start
  /// for a LoadScenario command, on the calling thread (never the simulation thread: a warm start's
  /// learn_for runs here). Validated like the start scenario, and held to what a running session can
  /// change (scenario_start.hpp, parse_live_scenario). Throws InputError naming the field.
  std::shared_ptr<ScenarioStart> prepare_scenario(const nlohmann::json& scenario) const;

  // --- reads (any thread, lock-free with respect to the simulation thread) ---
  SessionState state() const;
  /// Samples of `robot` with step ≥ `since` (see SampleRing::copy_since); an unknown robot copies nothing.
  RingRead copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out,
                      std::size_t max = SIZE_MAX) const;
  /// The configuration as of the last applied command (never null after construction).
  std::shared_ptr<const SessionView> view() const;
  /// Events with seq ≥ `seq`, at most `max` (missed > 0 if older ones were dropped from the log).
  EventBatch events_since(std::uint64_t seq, std::size_t max = SIZE_MAX) const;
  /// Seq of the newest event, 0 if none yet.
  std::uint64_t last_event_seq() const;
  LoopMetrics metrics() const;
  /// The steps a branch may start from now, and what the past holds (session_past.hpp).
  PastRange past() const;

  /// Rebuilds this session's robots as they were at step `at_step` of its current run into `into`
  /// (session_past.hpp, branch_replay.hpp: the state there bit for bit), on the worker thread, where
  /// `done` then runs with Reply{ok, step, time} or a refusal of field "at_step" (not_found: not in
  /// the past; conflict: it cannot be replayed exactly). Never blocks; answers like submit().
  SubmitStatus branch(std::int64_t at_step, std::shared_ptr<ScenarioStart> into, ReplyHandler done);

  // --- immutable after construction ---
  const std::string& id() const;    ///< random hex id of this session
  const RobotModel& robot() const;  ///< the robot (all robots share it)
  double auto_reset() const;        ///< LiveConfig::auto_reset [s], 0 = off
  /// What parse_command() needs for this session (its robot model).
  ActionContext action_context() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace psplab::live
