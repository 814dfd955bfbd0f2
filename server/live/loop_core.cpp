#include "server/live/loop_core.hpp"

#include <algorithm>
#include <chrono>

#include "server/live/loop_clock.hpp"
#include "server/live/scenario_start.hpp"
#include "server/live/session_export.hpp"

namespace psplab::live {

LoopCore::LoopCore(ScenarioStart& start, const std::array<SampleRing*, 1 + kMaxGhosts>& rings, Outbox& outbox,
                   SharedStatus& status, LoopCounters& counters)
    : outbox_(outbox), status_(status), counters_(counters) {
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    robots_[k] = std::make_unique<Robot>();
    robots_[k]->ring = rings[k];
  }
  install(start);
}

void LoopCore::install(ScenarioStart& start) {
  std::swap(robots_[0]->sim, start.main);
  for (std::size_t k = 1; k < robots_.size(); ++k) {
    std::swap(robots_[k]->sim, start.ghosts[k - 1]);
    if (robots_[k]->sim) robots_[k]->id = start.ghost_ids[k - 1] > 0 ? start.ghost_ids[k - 1] : next_ghost_++;
  }
  next_ghost_ = std::max(next_ghost_, start.next_ghost);
  for (auto& r : robots_) begin_run(*r);  // a forked or restored start runs on from its robots' step
  std::swap(timeline_, start.timeline);
  std::swap(timeline_times_, start.timeline_times);
  timeline_next_ = 0;
  status_.step.store(main().steps(), std::memory_order_release);
}

LoopCore::~LoopCore() = default;

const Simulation& LoopCore::main() const { return *robots_[0]->sim; }
bool LoopCore::faulted() const { return main().fault().has_value(); }
std::int64_t LoopCore::steps() const { return main().steps(); }

LoopCore::Robot* LoopCore::find(RobotId id) {
  for (auto& r : robots_)
    if (r->sim && r->id == id) return r.get();
  return nullptr;
}

const Simulation* LoopCore::robot(RobotId id) const {
  for (const auto& r : robots_)
    if (r->sim && r->id == id) return &*r->sim;
  return nullptr;
}

bool LoopCore::take_timing_change() { return std::exchange(timing_changed_, false); }

void LoopCore::copy_robots(std::optional<Simulation>& main, std::array<std::optional<Simulation>, kMaxGhosts>& ghosts,
                           std::array<RobotId, kMaxGhosts>& ghost_ids) const {
  for (std::size_t k = 0; k < robots_.size(); ++k) {  // copies: a rare allocation
    const Robot& r = *robots_[k];
    if (!r.sim || (k > 0 && r.sim->fault())) continue;
    (k == 0 ? main : ghosts[k - 1]).emplace(*r.sim);
    if (k > 0) ghost_ids[k - 1] = r.id;
  }
}

std::vector<std::pair<double, Command>> LoopCore::pending_timeline() const {
  std::vector<std::pair<double, Command>> out;
  for (std::size_t k = timeline_next_; k < timeline_.size(); ++k)
    out.emplace_back(timeline_times_[k], timeline_[k]->command);
  return out;
}

void LoopCore::set_compute_times(const std::function<double(RobotId)>& measured) {
  for (auto& r : robots_)
    if (r->sim && !r->sim->fault()) r->sim->set_last_compute_time(measured(r->id));
}

void LoopCore::snapshot(LoopSnapshot& out) const {
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    const Robot& r = *robots_[k];
    out.robots[k].present = false;
    if (r.sim) take_snapshot(*r.sim, r.id, out.robots[k]);
  }
  out.conditions = main().conditions();
  out.simulation = main().config();
  out.robot = main().model().params();
}

void LoopCore::report_view(PendingCommand& p) const {
  snapshot(p.snapshot);
  p.view_changed = true;
}

void LoopCore::emit(OutItem item) { outbox_.send(std::move(item), true); }

void LoopCore::reply(std::unique_ptr<PendingCommand> p, std::optional<EventKind> event) {
  counters_.count_command();
  OutItem item;
  item.step = p->reply.step = steps();
  item.time = p->reply.time = main().time();
  if (event && p->reply.ok) {
    item.kind = *event;
    item.command = std::move(p);
    outbox_.send(std::move(item), true);
    item.command = nullptr;
    return;
  }
  item.command = std::move(p);
  outbox_.send(std::move(item), false);
}

// A robot that has stepped (a forked or a restored session's) has its last sample in the ring at
// once, so that a paused one still has a pose to show.
void LoopCore::begin_run(Robot& r) {
  const bool stepped = r.sim && r.sim->steps() > 0;
  r.ring->begin_run(r.sim ? r.id : -1, stepped ? r.sim->steps() - 1 : 0);
  if (stepped) r.ring->push(r.sim->last_sample(), now_ns());
  r.at_stop = {};
  r.fault_sent = false;
}

// --- stepping --------------------------------------------------------------------------------

void LoopCore::publish(Robot& r, std::int64_t wall_ns) {
  const Sample& s = r.sim->last_sample();
  r.ring->push(s, wall_ns);
  for (const SimulationEvent& e : r.sim->last_events()) {
    if (e.event.kind == ControllerEventKind::saturated) continue;
    OutItem item;
    item.kind = e.event.kind == ControllerEventKind::rule_added ? EventKind::rule_added : EventKind::rule_pruned;
    item.step = s.step;
    item.time = s.time;
    item.robot = r.id;
    item.joint = e.joint;
    item.rules = s.rules[static_cast<std::size_t>(e.joint)];
    emit(std::move(item));
  }
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (s.at_stop[k] && !r.at_stop[k]) {
      OutItem item;
      item.kind = EventKind::hard_stop;
      item.step = s.step;
      item.time = s.time;
      item.robot = r.id;
      item.joint = j;
      emit(std::move(item));
    }
    r.at_stop[k] = s.at_stop[k];
  }
}

bool LoopCore::step(std::int64_t wall_ns) {
  try {
    return step_robots(wall_ns);
  } catch (const std::exception& e) {
    fail("step", &e);
  } catch (...) {
    fail("step", nullptr);
  }
  return false;
}

void LoopCore::fault_event(Robot& r, std::string message) {
  r.fault_sent = true;
  OutItem item;
  item.kind = EventKind::fault;
  item.step = r.sim->steps();
  item.time = r.sim->time();
  item.robot = r.id;
  item.fault = *r.sim->fault();
  item.limit = r.sim->fault_limit();
  item.message = std::move(message);
  emit(std::move(item));
}

void LoopCore::fail(const std::string& where, const std::exception* e) {
  const std::string message = "internal error in " + where + ": " + (e ? e->what() : "unknown exception");
  for (auto& r : robots_) {
    if (!r->sim || r->fault_sent) continue;
    r->sim->stop_on_internal_error();
    fault_event(*r, message);
  }
}

bool LoopCore::step_robots(std::int64_t wall_ns) {
  apply_due_timeline();
  if (faulted()) return false;
  step_wall_ns_ = wall_ns;
  for (auto& r : robots_) {
    if (!r->sim || r->fault_sent) continue;
    // The engine reads no clock: the controller's compute time is measured here, around the step's
    // first half (changes due, sense, reference, control), and handed to its second half.
    const std::int64_t begin = now_ns();
    if (r->sim->step_control() && r->sim->step_plant(interval_seconds(now_ns() - begin))) {
      publish(*r, wall_ns);
      continue;
    }
    fault_event(*r, {});
  }
  // disturbances of the main robot starting or ending at this step
  const Simulation& m = main();
  for (const DisturbanceEvent& d : m.last_disturbance_events()) {
    OutItem item;
    item.kind = d.started ? EventKind::disturbance_started : EventKind::disturbance_ended;
    item.step = m.last_sample().step;
    item.time = m.last_sample().time;
    item.id = d.id;
    emit(std::move(item));
  }
  status_.step.store(m.steps(), std::memory_order_release);
  counters_.count_step();
  return !faulted();
}

bool LoopCore::run_step_slice(std::int64_t end_ns) {
  if (!step_request_) return false;
  std::int64_t wall_ns = now_ns();
  for (std::int64_t k = 0; k < kStepSliceSteps && steps_left_ > 0; ++k) {
    if (!step(wall_ns)) {
      steps_left_ = 0;
      break;
    }
    --steps_left_;
    wall_ns = now_ns();
    if (wall_ns >= end_ns) break;
  }
  if (steps_left_ == 0) finish_step_request();
  return true;
}

void LoopCore::finish_step_request() {
  if (!step_request_) return;
  steps_left_ = 0;
  step_request_->state = state_now();
  reply(std::move(step_request_), std::nullopt);
}

}  // namespace psplab::live
