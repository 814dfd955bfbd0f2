// LiveSession's simulation thread (session_impl.hpp): steps every robot on its deadline, applies
// commands at step boundaries, never blocks on the worker or a client.
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "server/live/loop_clock.hpp"
#include "server/live/session_impl.hpp"

namespace psplab::live {

void LiveSession::Impl::realtime_setup() {
  std::string pinned;
  if (config.loop_cpu >= 0) {
    const std::string refused = pin_thread({config.loop_cpu});
    pinned = refused.empty() ? "; pinned to CPU " + std::to_string(config.loop_cpu)
                             : "; not pinned to CPU " + std::to_string(config.loop_cpu) + " (" + refused + ")";
  }
  const std::string slack = tighten_timer_slack() ? "; timer slack 1 ns" : "; timer slack unchanged";
  const std::string spin =
      config.spin_ns > 0 ? "; spins the last " + std::to_string(config.spin_ns / 1000) + " µs before a deadline" : "";
  if (!config.realtime_priority) {
    realtime_message = "simulation thread runs with normal priority" + pinned + slack + spin;
    return;
  }
  sched_param param{};
  param.sched_priority = std::max(1, sched_get_priority_max(SCHED_FIFO) / 2);
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  counters().set_realtime(err == 0);
  realtime_granted = err == 0;
  realtime_param = param;
  realtime_message = (err == 0 ? "simulation thread runs with SCHED_FIFO priority " +
                                      std::to_string(param.sched_priority)
                                : std::string("SCHED_FIFO not allowed (") + std::strerror(err) +
                                      "): simulation thread runs with normal priority") +
                     pinned + slack + spin;
}

void LiveSession::Impl::follow_speed(double speed) {
  if (!realtime_granted) return;
  const bool fifo = !std::isinf(speed);
  const sched_param normal{};
  pthread_setschedparam(pthread_self(), fifo ? SCHED_FIFO : SCHED_OTHER, fifo ? &realtime_param : &normal);
}

void LiveSession::Impl::drain_commands() {
  std::unique_ptr<PendingCommand> p;
  while (outbox().has_room(4) && inbox.try_pop(p)) core->apply(std::move(p));
}

void LiveSession::Impl::run_loop() {
  realtime_setup();
  follow_speed(core->speed());
  realtime_ready.store(true, std::memory_order_release);
  std::int64_t deadline = now_ns();
  while (!stopping.load(std::memory_order_acquire)) {
    try {
      if (!loop_once(deadline)) break;
    } catch (const std::exception& e) {  // nothing here should throw; if it does, the session faults
      core->fail("the simulation loop", &e);
    } catch (...) {
      core->fail("the simulation loop", nullptr);
    }
  }
  core->finish_step_request();
}

bool LiveSession::Impl::loop_once(std::int64_t& deadline) {
  const std::int64_t woke = now_ns();
  outbox().flush();
  drain_commands();
  if (core->take_timing_change()) {
    deadline = woke;
    follow_speed(core->speed());
  }
  if (core->paused() || core->faulted()) {
    if (core->run_step_slice()) {  // a long StepN, one slice between commands
      deadline = now_ns();
      return true;
    }
    const std::uint32_t seen = status().wake.load();  // submit() and stop() bump it after their change
    if (stopping.load()) return false;
    if (inbox_empty_hint()) status().wake.wait(seen);
    deadline = now_ns();
    return true;
  }
  const double speed = core->speed();
  const bool realtime = !std::isinf(speed);
  if (realtime) counters().record_jitter(woke - deadline);
  core->step(woke);
  const std::int64_t done = now_ns();
  counters().record_compute(done - woke);
  if ((++iterations & 1023) == 0) counters().set_cpu(thread_cpu_ns());
  if (!realtime) return true;
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 * scenario.simulation.control_period / speed));
  deadline += period_ns;
  if (done > deadline) {
    counters().count_overrun();
    if (done > deadline + period_ns) deadline = done;  // far behind: restart the clock, no burst of catch-up steps
  }
  counters().add_spin(wake_at(deadline, config.spin_ns));
  return true;
}

}  // namespace psplab::live
