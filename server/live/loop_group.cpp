// LoopGroup's thread: one pass over the members that are due, then one sleep to the earliest
// deadline (or a wait for a command while every member is paused).
#include "server/live/loop_group.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "server/live/loop_clock.hpp"
#include "server/live/loop_core.hpp"

namespace psplab::live {

LoopGroup::LoopGroup(LoopGroupConfig config) : config_(config), slots_(std::max<std::size_t>(1, config.capacity)) {
  thread_ = std::thread([this] { run(); });
  ready_.wait(false);
}

LoopGroup::~LoopGroup() {
  stopping_.store(true);
  wake();
  thread_.join();
}

void LoopGroup::join(LoopMember& member) {
  std::lock_guard lock(members_mutex_);
  for (auto& slot : slots_)
    if (slot.load() == nullptr) {
      member.loop_counters().set_realtime(realtime_granted_);
      slot.store(&member);
      wake();
      return;
    }
  throw std::length_error("the simulation thread steps " + std::to_string(slots_.size()) + " sessions at most");
}

void LoopGroup::leave(LoopMember& member) {
  std::lock_guard lock(members_mutex_);
  for (auto& slot : slots_)
    if (slot.load() == &member) slot.store(nullptr);
  // A pass that read the member before it was cleared is still running while the epoch is odd
  // (seq_cst: a pass that starts after the load below reads the cleared slot).
  const std::uint64_t e = epoch_.load();
  if (e % 2 == 1)
    while (epoch_.load() == e) std::this_thread::yield();
}

void LoopGroup::wake() {
  wake_.fetch_add(1);
  wake_.notify_one();
}

std::size_t LoopGroup::member_count() const {
  std::lock_guard lock(members_mutex_);
  return static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const auto& s) { return s.load() != nullptr; }));
}

void LoopGroup::setup() {
  std::string pinned;
  if (config_.cpu >= 0) {
    const std::string refused = pin_thread({config_.cpu});
    pinned = refused.empty() ? "; pinned to CPU " + std::to_string(config_.cpu)
                             : "; not pinned to CPU " + std::to_string(config_.cpu) + " (" + refused + ")";
  }
  const std::string slack = tighten_timer_slack() ? "; timer slack 1 ns" : "; timer slack unchanged";
  const std::string spin =
      config_.spin_ns > 0 ? "; spins the last " + std::to_string(config_.spin_ns / 1000) + " µs before a deadline" : "";
  const std::string steps =
      config_.capacity > 1 ? "; steps up to " + std::to_string(config_.capacity) + " sessions" : "";
  if (!config_.realtime_priority) {
    setup_message_ = "simulation thread runs with normal priority" + pinned + slack + spin + steps;
    return;
  }
  sched_param param{};
  param.sched_priority = std::max(1, sched_get_priority_max(SCHED_FIFO) / 2);
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  realtime_granted_ = fifo_now_ = err == 0;
  setup_message_ = (err == 0 ? "simulation thread runs with SCHED_FIFO priority " + std::to_string(param.sched_priority)
                             : std::string("SCHED_FIFO not allowed (") + std::strerror(err) +
                                   "): simulation thread runs with normal priority") +
                   pinned + slack + spin + steps;
}

void LoopGroup::follow_members(bool fifo) {
  if (!realtime_granted_ || fifo == fifo_now_) return;
  sched_param param{};
  param.sched_priority = fifo ? std::max(1, sched_get_priority_max(SCHED_FIFO) / 2) : 0;
  pthread_setschedparam(pthread_self(), fifo ? SCHED_FIFO : SCHED_OTHER, &param);
  fifo_now_ = fifo;
}

void LoopGroup::run() {
  setup();
  ready_.store(true);
  ready_.notify_all();
  const std::size_t n = slots_.size();
  std::vector<LoopMember*> seen(n, nullptr);  // what each slot held at the last pass
  std::vector<NextPass> next(n);
  std::int64_t scheduled = now_ns();  // the deadline this pass woke for
  std::int64_t spun = 0;              // spin before this pass, reported to every member
  bool realtime_member = false;       // some member stepped in real time at the last pass
  std::uint64_t passes = 0;
  while (!stopping_.load()) {
    const std::uint32_t wake_seen = wake_.load();
    epoch_.fetch_add(1);  // odd: members are in use
    const std::int64_t start = now_ns();
    const std::int64_t slice = realtime_member ? kSharedSliceNs : kStepSliceBudgetNs;
    const bool report_cpu = (++passes & 1023) == 0;
    const std::int64_t cpu = report_cpu ? thread_cpu_ns() : 0;
    bool realtime = false, soon = false;
    std::int64_t earliest = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i = 0; i < n; ++i) {
      LoopMember* m = slots_[i].load();
      if (m != seen[i]) {  // joined (a stale entry left by a member at the same address is due anyway)
        seen[i] = m;
        next[i] = NextPass{};
      }
      if (!m) continue;
      if (spun > 0) m->loop_counters().add_spin(spun);
      if (report_cpu) m->loop_counters().set_cpu(cpu);
      NextPass& due = next[i];
      if (due.kind != NextPass::Kind::at_deadline || due.deadline_ns <= start + kMergeWindowNs) {
        const std::int64_t woke = now_ns();
        due = m->pass(scheduled, woke, woke + slice);
      }
      if (due.kind == NextPass::Kind::at_deadline) {
        realtime = true;
        earliest = std::min(earliest, due.deadline_ns);
      }
      soon = soon || due.kind == NextPass::Kind::soon;
    }
    epoch_.fetch_add(1);  // even: no member in use
    realtime_member = realtime;
    spun = 0;
    follow_members(realtime || !soon);
    if (realtime) {  // members that want a pass soon get theirs at the next deadline (a slice each)
      // Behind its deadlines the thread never sleeps: a thread of its priority on its CPU (a second
      // server's loop) gets a turn here, where at SCHED_FIFO it would wait for this one to sleep.
      if (fifo_now_ && earliest <= now_ns()) sched_yield();
      spun = wake_at(earliest, spin_within(config_.spin_ns, earliest - scheduled));
      scheduled = earliest;
    } else if (!soon) {
      wake_.wait(wake_seen);
      scheduled = now_ns();
    } else {
      scheduled = now_ns();
    }
  }
}

}  // namespace psplab::live
