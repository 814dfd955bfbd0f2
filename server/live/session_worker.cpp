// LiveSession's worker thread (session_impl.hpp): takes what the simulation thread sends (replies,
// events, views), keeps the event log and the export record, and runs the handlers.
#include "server/live/event_text.hpp"
#include "server/live/session_impl.hpp"

namespace psplab::live {
namespace {

constexpr auto kWorkerIdle = std::chrono::milliseconds(1);  // sleep when the outbox is empty

}  // namespace

void LiveSession::Impl::handle(OutItem& item) {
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
    Event e = describe_event(item);
    if (p) p->reply.event_seq = e.seq;
    events.append(e);
    if (event_handler) event_handler(e);
    follow_faults(e);
  }
  if (p && p->handler) p->handler(p->reply);
}

void LiveSession::Impl::follow_faults(const Event& e) {
  if (config.auto_reset <= 0) return;
  if (e.kind == EventKind::fault && e.data.value("robot", -1) == kMainRobot)
    auto_reset_due =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.auto_reset));
  if (e.kind == EventKind::reset || e.kind == EventKind::scenario_loaded) auto_reset_due.reset();
}

void LiveSession::Impl::auto_reset_if_due() {
  if (!auto_reset_due || Clock::now() < *auto_reset_due) return;
  if (enqueue(Reset{true}, {}) != SubmitStatus::busy) auto_reset_due.reset();
}

SubmitStatus LiveSession::Impl::enqueue(Command command, ReplyHandler on_reply) {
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

void LiveSession::Impl::run_worker() {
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

}  // namespace psplab::live
