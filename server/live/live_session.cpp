#include "server/live/live_session.hpp"

#include <cmath>
#include <future>
#include <random>
#include <sstream>

#include "server/io/json_input.hpp"
#include "server/io/scenario.hpp"
#include "server/live/branch_replay.hpp"
#include "server/live/loop_clock.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_impl.hpp"

namespace psplab::live {
namespace {

using nlohmann::json;

// Items the loop hands the worker, waiting (with the outbox's 4096 of overflow): the worker takes
// them every pass, so this holds seconds of the busiest flood of events (3 rules a step).
constexpr std::size_t kOutboxCapacity = 1u << 12;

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

Scenario parse_start(const LiveConfig& config) {
  return parse_live_scenario(config.scenario, {config.base_dir, config.loop_timing, nullptr});
}

}  // namespace

LiveSession::Impl::Impl(LiveConfig c, std::optional<ScenarioStart> start)
    : config(std::move(c)),
      scenario(parse_start(config)),
      inbox(round_up_pow2(config.command_capacity)),
      id(random_id()),
      events(config.event_log_capacity) {
  if (!(config.speed == kUnlimitedSpeed || (config.speed >= kMinSpeed && config.speed <= kMaxSpeed)))
    throw InputError("speed", "must be in [0.1, 10] or unlimited");
  if (config.event_log_capacity < 1) throw InputError("event_log_capacity", "must be ≥ 1");
  if (!(config.auto_reset >= 0 && std::isfinite(config.auto_reset)))
    throw InputError("auto_reset", "must be ≥ 0 s (0 = off)");
  parts =
      std::make_unique<LoopParts>(start ? std::move(*start) : prepare_start(scenario, config.scenario["trajectory"]),
                                  round_up_pow2(config.sample_capacity), kOutboxCapacity, "live-" + id,
                                  config.ghost_sample_capacity == 0 ? 0 : round_up_pow2(config.ghost_sample_capacity));
  core = parts->core.get();
  core->set_timing(config.speed, config.start_paused);
  status().speed.store(config.speed);
  status().paused.store(config.start_paused);
  view = parts->book->view();
  past = std::make_unique<SessionPast>(scenario.simulation.control_period);
}

LiveSession::LiveSession(LiveConfig config) : impl_(std::make_unique<Impl>(std::move(config), std::nullopt)) {}

LiveSession::LiveSession(LiveConfig config, ScenarioStart start)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(start))) {}

LiveSession::~LiveSession() { stop(); }

void LiveSession::start() {
  Impl& m = *impl_;
  if (m.started) return;
  m.started = true;
  if (m.config.group) {
    m.group = m.config.group;
  } else {
    m.own_group = std::make_unique<LoopGroup>(
        LoopGroupConfig{m.config.realtime_priority, m.config.spin_ns, m.config.loop_cpu, 1});
    m.group = m.own_group.get();
    m.log(m.own_group->setup_message());
  }
  m.worker_thread = std::thread([&m] {
    if (m.config.loop_cpu >= 0) pin_thread(cpus_except(m.config.loop_cpu));  // off the loop's core
    m.run_worker();
  });
  try {
    m.group->join(m);
  } catch (const std::length_error& e) {
    m.loop_done.store(true, std::memory_order_release);
    m.worker_thread.join();
    m.stopped = true;
    throw;
  }
  m.accepting.store(true);
  m.log("live session " + m.id + " started");
}

void LiveSession::stop() {
  Impl& m = *impl_;
  if (!m.started || m.stopped) return;
  m.stopped = true;
  m.accepting.store(false);
  while (m.submitting.load() != 0) std::this_thread::yield();
  m.group->leave(m);  // from here on this thread is the loop's side
  m.outbox().flush();
  m.core->finish_step_request();
  m.outbox().flush();
  m.loop_done.store(true, std::memory_order_release);
  m.outbox().doorbell().ring();
  m.worker_thread.join();
  m.own_group.reset();
  m.log("live session " + m.id + " stopped");
}

SubmitStatus LiveSession::submit(Command command, ReplyHandler on_reply) {
  const SubmitStatus s = impl_->enqueue(std::move(command), std::move(on_reply));
  // a client's refusal; the worker's own requests (an anchor, an auto-reset) retry unseen
  if (s == SubmitStatus::busy) impl_->counters().count_busy();
  return s;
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
  const auto v = view();  // the one source of faults: the view the worker publishes with each fault event
  for (const RobotView& r : v->robots) {
    RobotStatus rs;
    rs.robot = r.robot;
    for (const auto& ring : m.rings())
      if (ring->robot() == r.robot) {
        rs.latest = ring->latest();
        if (rs.latest && rs.latest->robot != r.robot) rs.latest.reset();
      }
    rs.faulted = !r.fault.empty();
    if (r.robot == kMainRobot) s.faulted = rs.faulted;
    s.robots.push_back(std::move(rs));
  }
  return s;
}

RingRead LiveSession::copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out,
                                 std::size_t max) const {
  for (const auto& ring : impl_->rings())
    if (ring->robot() == robot) {
      const std::size_t before = out.size();
      RingRead r = ring->copy_since(since, out, max);
      std::erase_if(
          out, [&, i = std::size_t{0}](const StampedSample& s) mutable { return i++ >= before && s.robot != robot; });
      r.copied = out.size() - before;
      return r;
    }
  return RingRead{0, since, 0};
}

std::shared_ptr<const SessionView> LiveSession::view() const {
  std::lock_guard lock(impl_->view_mutex);
  return impl_->view;
}

EventBatch LiveSession::events_since(std::uint64_t seq, std::size_t max) const { return impl_->events.since(seq, max); }

std::uint64_t LiveSession::last_event_seq() const { return impl_->events.last_seq(); }

LoopMetrics LiveSession::metrics() const { return impl_->counters().snapshot(); }

PastRange LiveSession::past() const { return impl_->past->range(); }

SubmitStatus LiveSession::branch(std::int64_t at_step, std::shared_ptr<ScenarioStart> into, ReplyHandler done) {
  Impl& m = *impl_;
  constexpr std::size_t kMaxWaitingBranches = 4;  // each replays up to kAnchorSteps steps of every robot
  m.submitting.fetch_add(1);
  if (!m.accepting.load()) {
    m.submitting.fetch_sub(1);
    return SubmitStatus::stopped;
  }
  {
    const std::lock_guard lock(m.jobs_mutex);
    if (m.jobs.size() >= kMaxWaitingBranches) {
      m.submitting.fetch_sub(1);
      return SubmitStatus::busy;
    }
    const double period = m.scenario.simulation.control_period;
    m.jobs.push_back([&m, at_step, period, into = std::move(into), done = std::move(done)] {
      Reply r;
      try {
        replay_branch(m.past->plan(at_step), *into);
        r.step = at_step;
        r.time = static_cast<double>(at_step) * period;
      } catch (const BranchError& e) {
        r = refusal(e.code(), "at_step", e.what());
      } catch (const std::exception& e) {
        r = refusal(ErrorCode::internal, "at_step", std::string("the replay failed: ") + e.what());
      }
      done(r);
    });
    m.has_jobs.store(true, std::memory_order_release);
  }
  m.submitting.fetch_sub(1);
  m.outbox().doorbell().ring();
  return SubmitStatus::accepted;
}
const std::string& LiveSession::id() const { return impl_->id; }
const RobotModel& LiveSession::robot() const { return *impl_->scenario.robot; }
double LiveSession::auto_reset() const { return impl_->config.auto_reset; }
ActionContext LiveSession::action_context() const { return {impl_->scenario.robot.get(), "", 0}; }

}  // namespace psplab::live
