// LiveSession's passes on its LoopGroup's thread (session_impl.hpp, loop_group.hpp): commands at a
// step boundary, then a step on its deadline (or steps as fast as possible, or a StepN slice). It
// never blocks on the worker or a client.
#include <cmath>

#include "server/live/loop_clock.hpp"
#include "server/live/session_impl.hpp"

namespace psplab::live {

void LiveSession::Impl::drain_commands() {
  std::unique_ptr<PendingCommand> p;
  while (outbox().has_room(4) && inbox.try_pop(p)) core->apply(std::move(p));
}

NextPass LiveSession::Impl::pass(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t slice_end_ns) {
  try {
    const NextPass next = step_pass(scheduled_ns, woke_ns, slice_end_ns);
    outbox().ring_if_sent();
    return next;
  } catch (const std::exception& e) {  // nothing here should throw; if it does, the session faults
    core->fail("the simulation loop", &e);
  } catch (...) {
    core->fail("the simulation loop", nullptr);
  }
  outbox().ring_if_sent();
  return {NextPass::Kind::on_wake, 0};
}

NextPass LiveSession::Impl::step_pass(std::int64_t scheduled_ns, std::int64_t woke_ns, std::int64_t slice_end_ns) {
  outbox().flush();
  drain_commands();
  if (core->take_timing_change() || !clock_started) {  // the clock (re)starts on the group's deadline
    deadline = scheduled_ns;
    clock_started = true;
  }
  if (core->paused() || core->faulted()) {
    if (core->run_step_slice(slice_end_ns)) return {NextPass::Kind::soon, 0};  // a long StepN, one slice per pass
    return {inbox_empty_hint() ? NextPass::Kind::on_wake : NextPass::Kind::soon, 0};
  }
  const double speed = core->speed();
  if (std::isinf(speed)) {  // as fast as possible until the slice ends
    std::int64_t t = woke_ns;
    do {
      if (!core->step(t)) break;
      const std::int64_t done = now_ns();
      counters().record_compute(done - t);
      t = done;
    } while (t < slice_end_ns && !core->paused());
    return {NextPass::Kind::soon, 0};
  }
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 * scenario.simulation.control_period / speed));
  if (woke_ns - deadline > kMaxLagPeriods * period_ns)  // too far behind: drop the lag, keep the group's phase
    deadline += period_ns * ((woke_ns - deadline) / period_ns);
  counters().record_jitter(std::max<std::int64_t>(0, woke_ns - deadline));  // a merged pass may start early
  std::int64_t t = woke_ns;
  int steps = 0;
  do {  // the due step, then the missed ones (a few per pass) until the clock is caught up
    core->step(t);
    const std::int64_t done = now_ns();
    counters().record_compute(done - t);
    deadline += period_ns;
    if (done > deadline) counters().count_overrun();
    t = done;
  } while (++steps < kCatchUpSteps && deadline <= t && !core->paused() && !core->faulted());
  return {NextPass::Kind::at_deadline, deadline};
}

}  // namespace psplab::live
