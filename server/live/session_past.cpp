#include "server/live/session_past.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "server/live/loop_clock.hpp"

namespace psplab::live {
namespace {

constexpr std::size_t kReadChunk = 256;  ///< samples per ring read (80 KB of scratch)

/// [bytes] an anchor holds, about: the copies and what grows in them (rules, disturbances).
std::size_t anchor_bytes(const PastAnchor& a) {
  std::size_t bytes = sizeof(PastAnchor);
  const auto robot_bytes = [](const Simulation& sim) {
    std::size_t b = 3 * 512;  // controllers, references, noise state: allocated beside the Simulation
    for (int j = 0; j < 3; ++j) b += 2 * sim.controller(j).rules().size() * sizeof(FuzzyRule);
    return b + sim.disturbances().size() * 160;
  };
  if (a.main) bytes += robot_bytes(*a.main);
  for (const auto& g : a.ghosts)
    if (g) bytes += robot_bytes(*g);
  return bytes;
}

std::string steps_held(const PastRange& r) {
  return r.any ? "the past holds steps " + std::to_string(r.first_step) + " to " + std::to_string(r.last_step)
               : "nothing can be replayed yet";
}

bool is_kept_change(const Command& c) {
  return std::holds_alternative<ApplyActions>(c) || std::holds_alternative<AddGhost>(c) ||
         std::holds_alternative<RemoveGhost>(c);
}

}  // namespace

std::string gap_text(RobotId robot, std::int64_t from, std::int64_t to) {
  return "the compute times of robot " + std::to_string(robot) + " between steps " + std::to_string(from) + " and " +
         std::to_string(to) + " were not all recorded (the server fell behind); pick another step";
}

std::optional<std::uint32_t> compute_ticks(double seconds) {
  if (!(seconds >= 0) || seconds > 4.0) return std::nullopt;
  const auto ticks = static_cast<std::uint32_t>(std::llround(seconds * 1e9));
  if (compute_seconds(ticks) != seconds) return std::nullopt;
  return ticks;
}

double compute_seconds(std::uint32_t ticks) { return interval_seconds(ticks); }  // as the loop converts its own

SessionPast::SessionPast(double control_period)
    : span_steps_(static_cast<std::int64_t>(std::ceil(kPastSeconds / control_period - 1e-9))) {
  scratch_.reserve(kReadChunk);
}

SessionPast::Timing* SessionPast::timing(RobotId robot) {
  for (Timing& t : timings_)
    if (t.robot == robot) return &t;
  return nullptr;
}

const SessionPast::Timing* SessionPast::timing(RobotId robot) const {
  for (const Timing& t : timings_)
    if (t.robot == robot) return &t;
  return nullptr;
}

void SessionPast::take(PendingCommand& p, const SessionView& view) {
  if (p.anchor) {
    p.anchor->info = view.scenario;
    p.anchor->trajectory = view.trajectory;
    return add_anchor(std::move(p.anchor));
  }
  if (!p.reply.ok || p.from_timeline) return;  // a timeline entry: the anchors carry the ones pending
  if (std::holds_alternative<Reset>(p.command) || std::holds_alternative<LoadScenario>(p.command))
    start_run();
  else
    add_change(p.reply.step, p.command, p.robot);
}

void SessionPast::add_anchor(std::shared_ptr<PastAnchor> anchor) {
  const std::size_t bytes = anchor_bytes(*anchor);
  const std::lock_guard lock(mutex_);
  anchor->seq = ++seq_;
  anchor_bytes_ += bytes;
  anchors_.push_back(std::move(anchor));
  trim();
}

void SessionPast::add_change(std::int64_t step, const Command& command, RobotId new_robot) {
  if (!is_kept_change(command)) return;
  const std::lock_guard lock(mutex_);
  if (anchors_.empty()) return;  // nothing to replay it from
  changes_.push_back(PastChange{++seq_, step, command, new_robot});
  trim();
}

void SessionPast::start_run() {
  const std::lock_guard lock(mutex_);
  anchors_.clear();
  changes_.clear();
  anchor_bytes_ = 0;
}

void SessionPast::follow(const std::array<std::unique_ptr<SampleRing>, 1 + kMaxGhosts>& rings) {
  for (std::size_t k = 0; k < rings.size(); ++k) {
    Cursor& c = cursors_[k];
    for (;;) {
      scratch_.clear();
      RingRead read = rings[k]->copy_since(c.next_step, scratch_, kReadChunk);
      if (read.run == 0) break;
      if (read.run != c.run) {  // a new run in this slot: from its oldest sample held
        scratch_.clear();
        read = rings[k]->copy_since(0, scratch_, kReadChunk);
        c.run = read.run;
      }
      c.next_step = read.next_step;
      if (scratch_.empty()) break;
      const RobotId robot = scratch_.front().robot;
      const std::lock_guard lock(mutex_);
      Timing* t = timing(robot);
      if (!t) {
        timings_.push_back(Timing{robot, read.run, scratch_.front().sample.step, {}});
        t = &timings_.back();
      }
      if (t->run != read.run) {  // the robot's steps started over (a reset)
        t->run = read.run;
        t->ns.clear();
        t->first_step = scratch_.front().sample.step;
      }
      for (const StampedSample& s : scratch_) {
        const auto ticks = compute_ticks(s.sample.compute_time);
        if (s.sample.step != t->end_step() || !ticks) {  // a gap: the record starts again after it
          t->ns.clear();
          t->first_step = s.sample.step + (ticks ? 0 : 1);
          if (!ticks) continue;
        }
        t->ns.push_back(*ticks);
      }
      trim();
      if (read.copied < kReadChunk) break;
    }
  }
}

std::optional<std::int64_t> SessionPast::newest_anchor_step() const {
  const std::lock_guard lock(mutex_);
  if (anchors_.empty()) return std::nullopt;
  return anchors_.back()->step;
}

void SessionPast::trim() {
  if (anchors_.empty()) {
    timings_.clear();
    return;
  }
  std::int64_t newest = anchors_.back()->step;
  if (const Timing* main = timing(kMainRobot)) newest = std::max(newest, main->end_step());
  const std::int64_t oldest_wanted = newest - span_steps_;
  // the anchor at or before the span's first step starts the span; the ones before it go, and
  // with a flood of changes, anchors until the changes fit
  while (anchors_.size() > 1 && (anchors_[1]->step <= oldest_wanted ||
                                 (changes_.size() > kMaxPastChanges && changes_.front().seq < anchors_[1]->seq))) {
    anchor_bytes_ -= anchor_bytes(*anchors_.front());
    anchors_.pop_front();
  }
  while (!changes_.empty() && changes_.front().seq < anchors_.front()->seq) changes_.pop_front();
  while (changes_.size() > kMaxPastChanges) {  // one anchor left and still too many: start afresh
    changes_.clear();
    anchors_.clear();
    anchor_bytes_ = 0;
    return;
  }
  const std::int64_t from = anchors_.front()->step;
  const auto needed = [&](RobotId robot) {
    for (const auto& a : anchors_) {
      if (robot == kMainRobot) return true;
      for (std::size_t k = 0; k < a->ghosts.size(); ++k)
        if (a->ghosts[k] && a->ghost_ids[k] == robot) return true;
    }
    return std::any_of(changes_.begin(), changes_.end(), [&](const PastChange& c) { return c.robot == robot; });
  };
  // (a ghost's first samples may come before the change that made it: kept while they are recent)
  std::erase_if(timings_, [&](const Timing& t) { return t.end_step() <= from && !needed(t.robot); });
  for (Timing& t : timings_)
    while (!t.ns.empty() && t.first_step < from) {
      t.ns.pop_front();
      ++t.first_step;
    }
}

PastRange SessionPast::range_locked() const {
  PastRange r;
  r.anchors = anchors_.size();
  r.bytes = anchor_bytes_ + changes_.size() * sizeof(PastChange);
  for (const Timing& t : timings_) r.bytes += t.ns.bytes();
  if (anchors_.empty()) return r;
  const Timing* main = timing(kMainRobot);
  const std::int64_t recorded_from = main ? main->first_step : anchors_.back()->step;
  // the oldest anchor the main robot's compute times reach back to (after a gap in them: the first after it)
  const auto first =
      std::find_if(anchors_.begin(), anchors_.end(), [&](const auto& a) { return a->step >= recorded_from; });
  if (first == anchors_.end()) return r;
  r.any = true;
  r.first_step = (*first)->step;
  // a step is reached when the main robot's steps before it are recorded
  r.last_step = std::max(anchors_.back()->step, main ? main->end_step() : anchors_.back()->step);
  return r;
}

PastRange SessionPast::range() const {
  const std::lock_guard lock(mutex_);
  return range_locked();
}

BranchPlan SessionPast::plan(std::int64_t at_step) const {
  const std::lock_guard lock(mutex_);
  const PastRange r = range_locked();
  if (!r.any || at_step < r.first_step || at_step > r.last_step)
    throw BranchError(ErrorCode::not_found, "step " + std::to_string(at_step) +
                                                " is not in the session's past: " + steps_held(r) +
                                                " (at most the last " + std::to_string(static_cast<int>(kPastSeconds)) +
                                                " s of simulated time since the last reset)");
  // the newest anchor at or before the step (anchors come in step order within a run)
  auto it = std::find_if(anchors_.rbegin(), anchors_.rend(), [&](const auto& a) { return a->step <= at_step; });
  BranchPlan plan;
  plan.anchor = *it;
  plan.at_step = at_step;
  const PastAnchor& a = *plan.anchor;
  std::vector<std::pair<RobotId, std::int64_t>> robots;  // each robot replayed, from its first step
  robots.emplace_back(kMainRobot, a.step);
  for (std::size_t k = 0; k < a.ghosts.size(); ++k)
    if (a.ghosts[k]) robots.emplace_back(a.ghost_ids[k], a.step);
  for (const PastChange& c : changes_)
    if (c.seq > a.seq && c.step <= at_step) {
      plan.changes.push_back(c);
      if (std::holds_alternative<AddGhost>(c.command)) robots.emplace_back(c.robot, c.step);
    }
  for (const auto& [robot, from] : robots) {
    if (from >= at_step) continue;
    const Timing* t = timing(robot);
    if (!t || t->first_step > from) throw BranchError(ErrorCode::conflict, gap_text(robot, from, at_step));
    // up to at_step, or fewer if the robot stopped on a fault or was removed before (the replay checks)
    const std::int64_t to = std::max(from, std::min(at_step, t->end_step()));
    ComputeTimes times{robot, from, {}};
    times.ns = t->ns.copy(static_cast<std::size_t>(from - t->first_step), static_cast<std::size_t>(to - t->first_step));
    plan.compute.push_back(std::move(times));
  }
  return plan;
}

}  // namespace psplab::live
