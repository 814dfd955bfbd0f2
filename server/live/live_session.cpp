#include "server/live/live_session.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <future>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "server/io/json_input.hpp"
#include "server/live/loop_core.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_export.hpp"
#include "server/io/scenario.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kOutboxCapacity = 1u << 16;
constexpr auto kWorkerIdle = std::chrono::milliseconds(1);

std::int64_t now_ns() { return Clock::now().time_since_epoch().count(); }

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 2;
  while (p < n) p <<= 1;
  return p;
}

std::string random_id() {
  std::random_device rd;
  std::ostringstream os;
  os << std::hex << rd() << rd();
  return os.str();
}

/// Sleeps until `deadline_ns` on CLOCK_MONOTONIC (the clock of steady_clock), absolute.
void sleep_until(std::int64_t deadline_ns) {
  timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000), static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

Scenario parse_start(const LiveConfig& config) {
  return parse_live_scenario(config.scenario, {config.base_dir, config.loop_timing, nullptr});
}

}  // namespace

struct LiveSession::Impl {
  explicit Impl(LiveConfig c)
      : config(std::move(c)), scenario(parse_start(config)), inbox(round_up_pow2(config.command_capacity)), id(random_id()) {
    if (!(config.speed == kUnlimitedSpeed || (config.speed >= kMinSpeed && config.speed <= kMaxSpeed)))
      throw InputError("speed", "must be in [0.1, 10] or unlimited");
    if (config.event_log_capacity < 1) throw InputError("event_log_capacity", "must be ≥ 1");
    if (!(config.auto_reset >= 0 && std::isfinite(config.auto_reset)))
      throw InputError("auto_reset", "must be ≥ 0 s (0 = off)");
    parts = std::make_unique<LoopParts>(prepare_start(scenario, config.scenario["trajectory"]),
                                        round_up_pow2(config.sample_capacity), kOutboxCapacity);
    core = parts->core.get();
    core->set_timing(config.speed, config.start_paused);
    status().speed.store(config.speed);
    status().paused.store(config.start_paused);
    view = core->make_view();
    record.restart(core->baseline());
    event_log.resize(config.event_log_capacity);
  }

  void log(const std::string& line) const {
    if (config.log) config.log(line);
  }

  // --- simulation thread ---
  void realtime_setup() {
    if (!config.realtime_priority) return;
    sched_param param{};
    param.sched_priority = std::max(1, sched_get_priority_max(SCHED_FIFO) / 2);
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    counters().set_realtime(err == 0);
    realtime_granted = err == 0;
    realtime_param = param;
    realtime_message = err == 0 ? "simulation thread runs with SCHED_FIFO priority " + std::to_string(param.sched_priority)
                                : std::string("SCHED_FIFO not allowed (") + std::strerror(err) + "): simulation thread runs with normal priority";
  }

  /// With SCHED_FIFO granted: FIFO while stepping in real time, normal priority while stepping as
  /// fast as possible (which never sleeps and would otherwise starve the other threads of its core).
  void follow_speed(double speed) {
    if (!realtime_granted) return;
    const bool fifo = !std::isinf(speed);
    const sched_param normal{};
    pthread_setschedparam(pthread_self(), fifo ? SCHED_FIFO : SCHED_OTHER, fifo ? &realtime_param : &normal);
  }

  /// Applies queued commands while the outbox has room for their replies and events.
  void drain_commands() {
    std::unique_ptr<PendingCommand> p;
    while (outbox().has_room(4) && inbox.try_pop(p)) core->apply(std::move(p));
  }

  void run_loop() {
    realtime_setup();
    follow_speed(core->speed());
    realtime_ready.store(true, std::memory_order_release);
    std::int64_t deadline = now_ns();
    while (!stopping.load(std::memory_order_acquire)) {
      const std::int64_t woke = now_ns();
      outbox().flush();
      drain_commands();
      if (core->take_timing_change()) {
        deadline = woke;
        follow_speed(core->speed());
      }
      if (core->paused() || core->faulted()) {
        const std::uint32_t seen = status().wake.load();  // submit() and stop() bump it after their change
        if (stopping.load()) break;
        if (inbox_empty_hint()) status().wake.wait(seen);
        deadline = now_ns();
        continue;
      }
      const double speed = core->speed();
      const bool realtime = !std::isinf(speed);
      if (realtime) counters().record_jitter(woke - deadline);
      core->step(woke);
      const std::int64_t done = now_ns();
      counters().record_compute(done - woke);
      if (!realtime) continue;
      const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 * scenario.simulation.control_period / speed));
      deadline += period_ns;
      if (done > deadline) {
        counters().count_overrun();
        if (done > deadline + period_ns) deadline = done;  // far behind: restart the clock, no burst of catch-up steps
      }
      sleep_until(deadline);
    }
  }

  bool inbox_empty_hint() const { return inbox.free_cells() == inbox.capacity(); }

  // --- worker thread ---
  Event make_event(const OutItem& item) const {
    Event e;
    e.seq = item.seq;
    e.kind = item.kind;
    e.step = item.step;
    e.time = item.time;
    const PendingCommand* p = item.command.get();
    switch (item.kind) {
      case EventKind::change_applied: {
        const auto& a = std::get<ApplyActions>(p->command);
        json actions = json::array();
        for (const Action& action : a.actions) actions.push_back({{action.key, action.value}});
        bool controller_only = !a.actions.empty();
        for (const Action& action : a.actions) controller_only = controller_only && is_controller_action(action);
        e.data = {{"robot", controller_only ? json(a.robot) : json(nullptr)}, {"actions", actions}, {"what", p->what},
                  {"timeline", p->from_timeline}};
        std::string text;
        for (const std::string& w : p->what) text += (text.empty() ? "" : "; ") + w;
        e.description = text;
        break;
      }
      case EventKind::disturbance_started:
      case EventKind::disturbance_ended:
        e.data = {{"id", item.id}};
        e.description = "disturbance " + std::to_string(item.id) + (item.kind == EventKind::disturbance_started ? " started" : " ended");
        break;
      case EventKind::rule_added:
      case EventKind::rule_pruned:
        e.data = {{"robot", item.robot}, {"joint", item.joint}, {"rules", item.rules}};
        e.description = std::string(item.kind == EventKind::rule_added ? "rule added" : "rule pruned") + " on joint " +
                        std::to_string(item.joint) + " of robot " + std::to_string(item.robot) + ": R = " + std::to_string(item.rules);
        break;
      case EventKind::fault: {
        const std::string text = fault_text(item.fault, item.limit);
        e.data = {{"robot", item.robot}, {"fault", to_string(item.fault)},
                  {"limit", item.limit == Reach::ok ? json(nullptr) : json(to_string(item.limit))}, {"text", text}};
        e.description = "robot " + std::to_string(item.robot) + " stopped: " + text;
        break;
      }
      case EventKind::hard_stop:
        e.data = {{"robot", item.robot}, {"joint", item.joint}};
        e.description = "robot " + std::to_string(item.robot) + " actuator " + std::to_string(item.joint) + " on a hard stop";
        break;
      case EventKind::paused: e.description = "paused"; break;
      case EventKind::resumed: e.description = "resumed"; break;
      case EventKind::reset:
        e.data = p->reply.body;
        e.description = p->reply.body.value("auto", false)
                            ? "auto reset after fault (" + p->reply.body.value("fault", "") + ")"
                            : "reset";
        break;
      case EventKind::speed_changed: {
        const double s = std::get<SetSpeed>(p->command).factor;
        e.data = {{"speed", std::isinf(s) ? json("max") : json(s)}};
        e.description = std::isinf(s) ? "speed: as fast as possible" : "speed ×" + json(s).dump();
        break;
      }
      case EventKind::ghost_added:
        e.data = p->reply.body;
        e.description = "ghost " + p->reply.body["robot"].dump() + " added";
        break;
      case EventKind::ghost_removed:
        e.data = p->reply.body;
        e.description = "ghost " + p->reply.body["robot"].dump() + " removed";
        break;
      case EventKind::scenario_loaded: {
        e.data = p->reply.body;
        const json& info = p->reply.body["scenario"];
        const std::string title = info.value("title", "");
        e.description = "scenario " + info["name"].dump() + " loaded" + (title.empty() ? "" : ": " + title);
        break;
      }
      case EventKind::events_lost:
        e.data = {{"count", item.id}};
        e.description = std::to_string(item.id) + " events lost";
        break;
    }
    return e;
  }

  /// Handles one item: view, export record, event log, handlers, the auto reset's deadline.
  void handle(OutItem& item) {
    PendingCommand* p = item.command.get();
    if (item.view) {
      std::lock_guard lock(view_mutex);
      view = item.view;
    }
    if (p) {
      if (p->view) {
        std::lock_guard lock(view_mutex);
        view = p->view;
      }
      if (p->baseline) record.restart(std::move(*p->baseline));
      if (const auto* a = std::get_if<ApplyActions>(&p->command); a && p->reply.ok)
        record.add(p->reply.step, scenario.simulation.control_period, a->actions, a->robot);
      if (std::holds_alternative<ExportScenario>(p->command))
        p->reply.body = record.scenario(p->reply.step, scenario.simulation.control_period, "live-" + id);
    }
    if (item.seq != 0) {
      Event e = make_event(item);
      if (p) p->reply.event_seq = e.seq;
      {
        std::lock_guard lock(event_mutex);
        event_log[(e.seq - 1) % event_log.size()] = e;
        last_seq = e.seq;
      }
      if (event_handler) event_handler(e);
      follow_faults(e);
    }
    if (p && p->handler) p->handler(p->reply);
  }

  /// With auto_reset on: a fault of the main robot sets the deadline of the session's own reset; a
  /// reset or a loaded scenario (by anyone) clears it.
  void follow_faults(const Event& e) {
    if (config.auto_reset <= 0) return;
    if (e.kind == EventKind::fault && e.data.value("robot", -1) == kMainRobot)
      auto_reset_due =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.auto_reset));
    if (e.kind == EventKind::reset || e.kind == EventKind::scenario_loaded) auto_reset_due.reset();
  }

  /// Submits the automatic reset once it is due (through the queue like any client: the loop never
  /// waits for it; refused if someone reset first). A full queue is retried on the next pass.
  void auto_reset_if_due() {
    if (!auto_reset_due || Clock::now() < *auto_reset_due) return;
    if (enqueue(Reset{true}, {}) != SubmitStatus::busy) auto_reset_due.reset();
  }

  /// LiveSession::submit().
  SubmitStatus enqueue(Command command, ReplyHandler on_reply) {
    submitting.fetch_add(1);
    if (!accepting.load()) {
      submitting.fetch_sub(1);
      return SubmitStatus::stopped;
    }
    auto p = std::make_unique<PendingCommand>();
    p->command = std::move(command);
    p->handler = std::move(on_reply);
    const bool queued = inbox.try_push(p);
    submitting.fetch_sub(1);
    if (!queued) {
      counters().count_busy();
      return SubmitStatus::busy;
    }
    status().wake.fetch_add(1);
    status().wake.notify_one();
    return SubmitStatus::accepted;
  }

  void run_worker() {
    OutItem item;
    for (;;) {
      bool any = false;
      while (outbox().queue().try_pop(item)) {
        any = true;
        handle(item);
        item = OutItem{};
      }
      auto_reset_if_due();
      if (!any) {
        if (loop_done.load(std::memory_order_acquire)) {
          if (outbox().queue().try_pop(item)) {  // the last items after the loop ended
            handle(item);
            item = OutItem{};
            continue;
          }
          break;
        }
        std::this_thread::sleep_for(kWorkerIdle);
      }
    }
    // commands the loop never took
    std::unique_ptr<PendingCommand> p;
    while (inbox.try_pop(p))
      if (p->handler) p->handler(refusal(ErrorCode::stopped, "", "the session stopped"));
  }

  LiveConfig config;
  Scenario scenario;
  BoundedQueue<std::unique_ptr<PendingCommand>> inbox;
  std::unique_ptr<LoopParts> parts;
  LoopCore* core = nullptr;
  LoopCounters& counters() { return parts->counters; }
  const LoopCounters& counters() const { return parts->counters; }
  Outbox& outbox() { return parts->outbox; }
  SharedStatus& status() { return parts->status; }
  const SharedStatus& status() const { return parts->status; }
  const std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts>& rings() const { return parts->rings; }
  std::string id;

  mutable std::mutex view_mutex;
  std::shared_ptr<const SessionView> view;
  SessionRecord record;  ///< worker only
  mutable std::mutex event_mutex;
  std::vector<Event> event_log;  ///< ring by seq
  std::uint64_t last_seq = 0;
  EventHandler event_handler;
  std::optional<Clock::time_point> auto_reset_due;  ///< worker only: when to reset after a main-robot fault

  std::atomic<bool> accepting{false};
  std::atomic<int> submitting{0};
  std::atomic<bool> stopping{false};
  std::atomic<bool> loop_done{false};
  std::atomic<bool> realtime_ready{false};
  std::string realtime_message;
  bool realtime_granted = false;  ///< simulation thread only
  sched_param realtime_param{};
  std::thread loop_thread, worker_thread;
  bool started = false, stopped = false;
};

LiveSession::LiveSession(LiveConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

LiveSession::~LiveSession() { stop(); }

void LiveSession::start() {
  Impl& m = *impl_;
  if (m.started) return;
  m.started = true;
  m.accepting.store(true);
  m.loop_thread = std::thread([&m] {
    m.run_loop();
    m.loop_done.store(true, std::memory_order_release);
  });
  m.worker_thread = std::thread([&m] { m.run_worker(); });
  while (!m.realtime_ready.load(std::memory_order_acquire)) std::this_thread::yield();
  if (!m.realtime_message.empty()) m.log(m.realtime_message);
  m.log("live session " + m.id + " started");
}

void LiveSession::stop() {
  Impl& m = *impl_;
  if (!m.started || m.stopped) return;
  m.stopped = true;
  m.accepting.store(false);
  while (m.submitting.load() != 0) std::this_thread::yield();
  m.stopping.store(true, std::memory_order_release);
  m.status().wake.fetch_add(1);
  m.status().wake.notify_all();
  m.loop_thread.join();
  m.worker_thread.join();
  m.log("live session " + m.id + " stopped");
}

SubmitStatus LiveSession::submit(Command command, ReplyHandler on_reply) {
  return impl_->enqueue(std::move(command), std::move(on_reply));
}

Reply LiveSession::call(Command command, std::chrono::milliseconds timeout) {
  auto promise = std::make_shared<std::promise<Reply>>();
  auto future = promise->get_future();
  const SubmitStatus s = submit(std::move(command), [promise](const Reply& r) { promise->set_value(r); });
  if (s == SubmitStatus::busy) return refusal(ErrorCode::busy, "", "the command queue is full");
  if (s == SubmitStatus::stopped) return refusal(ErrorCode::stopped, "", "the session is not running");
  if (future.wait_for(timeout) != std::future_status::ready) return refusal(ErrorCode::busy, "", "no reply in time");
  return future.get();
}

void LiveSession::set_event_handler(EventHandler handler) { impl_->event_handler = std::move(handler); }

std::shared_ptr<ScenarioStart> LiveSession::prepare_scenario(const json& scenario) const {
  const Impl& m = *impl_;
  const Scenario s = parse_live_scenario(scenario, {".", m.config.loop_timing, &m.scenario});
  try {
    return std::make_shared<ScenarioStart>(prepare_start(s, scenario.at("trajectory")));
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {  // the engine's own checks (SimulationError, ParamError)
    throw InputError("scenario", e.what());
  }
}

SessionState LiveSession::state() const {
  const Impl& m = *impl_;
  SessionState s;
  s.step = m.status().step.load(std::memory_order_acquire);
  s.time = static_cast<double>(s.step) * m.scenario.simulation.control_period;
  s.paused = m.status().paused.load(std::memory_order_acquire);
  s.speed = m.status().speed.load(std::memory_order_acquire);
  s.faulted = m.status().faulted.load(std::memory_order_acquire);
  const auto v = view();
  for (const RobotView& r : v->robots) {
    RobotStatus rs;
    rs.robot = r.robot;
    for (const auto& ring : m.rings())
      if (ring->robot() == r.robot) {
        rs.latest = ring->latest();
        if (rs.latest && rs.latest->robot != r.robot) rs.latest.reset();
      }
    rs.faulted = !r.fault.empty();
    s.robots.push_back(std::move(rs));
  }
  return s;
}

RingRead LiveSession::copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out, std::size_t max) const {
  for (const auto& ring : impl_->rings())
    if (ring->robot() == robot) {
      const std::size_t before = out.size();
      RingRead r = ring->copy_since(since, out, max);
      std::erase_if(out, [&, i = std::size_t{0}](const StampedSample& s) mutable { return i++ >= before && s.robot != robot; });
      r.copied = out.size() - before;
      return r;
    }
  return RingRead{0, since, 0};
}

std::shared_ptr<const SessionView> LiveSession::view() const {
  std::lock_guard lock(impl_->view_mutex);
  return impl_->view;
}

EventBatch LiveSession::events_since(std::uint64_t seq, std::size_t max) const {
  const Impl& m = *impl_;
  EventBatch b;
  std::lock_guard lock(m.event_mutex);
  const std::uint64_t capacity = m.event_log.size();
  const std::uint64_t oldest = m.last_seq >= capacity ? m.last_seq - capacity + 1 : 1;
  seq = std::max<std::uint64_t>(seq, 1);
  if (seq < oldest) {
    b.missed = oldest - seq;
    seq = oldest;
  }
  for (; seq <= m.last_seq && b.events.size() < max; ++seq) b.events.push_back(m.event_log[(seq - 1) % capacity]);
  b.next_seq = seq;
  return b;
}

std::uint64_t LiveSession::last_event_seq() const {
  std::lock_guard lock(impl_->event_mutex);
  return impl_->last_seq;
}

LoopMetrics LiveSession::metrics() const { return impl_->counters().snapshot(); }
const std::string& LiveSession::id() const { return impl_->id; }
const RobotModel& LiveSession::robot() const { return *impl_->scenario.robot; }
double LiveSession::auto_reset() const { return impl_->config.auto_reset; }
ActionContext LiveSession::action_context() const { return {impl_->scenario.robot.get(), "", 0}; }

}  // namespace psplab::live
