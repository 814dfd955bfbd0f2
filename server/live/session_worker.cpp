// LiveSession's worker thread (session_impl.hpp): takes what the simulation thread sends (replies,
// events) through the session's book (views, reply bodies, the export record), keeps the event log
// and runs the handlers.
#include <algorithm>

#include "server/live/event_text.hpp"
#include "server/live/live_json.hpp"
#include "server/live/session_impl.hpp"

namespace psplab::live {
namespace {

// Longest sleep of an idle worker: the loop's doorbell wakes it sooner for every item.
constexpr auto kWorkerIdle = std::chrono::milliseconds(100);

std::string item_text(const OutItem& item) {
  if (item.command) return "the reply to " + std::string(command_name(item.command->command));
  return "event " + std::string(to_string(item.kind));
}

}  // namespace

void LiveSession::Impl::handle(OutItem& item) {
  PendingCommand* p = item.command.get();
  parts->book->take(item);
  if (item.view || (p && p->view)) {
    std::lock_guard lock(view_mutex);
    view = parts->book->view();
  }
  if (p) past->take(*p, *parts->book->view());
  if (item.seq != 0) {
    Event e = describe_event(item);
    if (p) p->reply.event_seq = e.seq;
    events.append(e);
    if (event_handler) {
      try {  // a failing subscriber loses its event; the reply below still goes out
        event_handler(e);
      } catch (const std::exception& x) {
        log("session " + id + ": the event handler failed on " + std::string(to_string(e.kind)) + ": " + x.what());
      }
    }
    follow_faults(e);
  }
  if (p && p->handler) p->handler(p->reply);
}

void LiveSession::Impl::handle_guarded(OutItem& item) {
  if (!item.message.empty()) log("session " + id + ": " + item.message);
  try {
    handle(item);
  } catch (const std::exception& e) {  // a handler's or the record's failure ends neither the worker nor the session
    log("session " + id + ": internal error handling " + item_text(item) + ": " + e.what());
  } catch (...) {
    log("session " + id + ": internal error handling " + item_text(item) + ": unknown exception");
  }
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

void LiveSession::Impl::anchor_if_due() {
  if (anchor_asked) return;
  const std::int64_t step = status().step.load(std::memory_order_acquire);
  const auto newest = past->newest_anchor_step();
  if (newest && step >= *newest && step < *newest + kAnchorSteps) return;
  if (enqueue(TakeAnchor{}, [this](const Reply&) { anchor_asked = false; }) == SubmitStatus::accepted)
    anchor_asked = true;
}

void LiveSession::Impl::run_jobs() {
  if (!has_jobs.load(std::memory_order_acquire)) return;
  std::vector<std::function<void()>> now;
  {
    const std::lock_guard lock(jobs_mutex);
    now.swap(jobs);
    has_jobs.store(false, std::memory_order_release);
  }
  for (auto& job : now) job();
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
  if (!queued) return SubmitStatus::busy;
  group->wake();
  return SubmitStatus::accepted;
}

void LiveSession::Impl::run_worker() {
  OutItem item;
  for (;;) {
    bool any = false;
    while (outbox().queue().try_pop(item)) {
      any = true;
      handle_guarded(item);
      item = OutItem{};
    }
    auto_reset_if_due();
    past->follow(rings());
    anchor_if_due();
    run_jobs();
    if (!any) {
      if (loop_done.load(std::memory_order_acquire)) {
        if (outbox().queue().try_pop(item)) {  // the last items after the loop ended
          handle_guarded(item);
          item = OutItem{};
          continue;
        }
        break;
      }
      auto idle = std::chrono::duration_cast<std::chrono::nanoseconds>(kWorkerIdle);
      if (auto_reset_due)
        idle = std::clamp(std::chrono::duration_cast<std::chrono::nanoseconds>(*auto_reset_due - Clock::now()),
                          std::chrono::nanoseconds(0), idle);
      outbox().doorbell().wait(idle,
                               [&] { return outbox().queue().has_item() || has_jobs.load() || loop_done.load(); });
    }
  }
  run_jobs();  // posted before the loop ended: they answer from the past as it is
  // commands the loop never took
  std::unique_ptr<PendingCommand> p;
  while (inbox.try_pop(p))
    if (p->handler) p->handler(refusal(ErrorCode::stopped, "", "the session stopped"));
}

}  // namespace psplab::live
