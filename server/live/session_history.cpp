#include "server/live/session_history.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace psplab::live {
namespace {

constexpr std::size_t kChunk = 4096;   ///< samples per ring read (2 MB of scratch)
constexpr int kMaxChunksPerPoll = 64;  ///< a session at unlimited speed cannot hold the recorder

/// ⌈x⌉ for a quotient of decimal settings, without 1e-3 / 1e-4 rounding up to 11.
std::int64_t ceil_ratio(double x) { return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(x - 1e-9))); }

std::size_t rows_for(double seconds, double row_period, std::size_t max) {
  return std::min(max, static_cast<std::size_t>(ceil_ratio(seconds / row_period)));
}

}  // namespace

HistoryLayout HistoryLayout::for_period(double control_period) {
  if (!(control_period > 0)) throw std::invalid_argument("the history needs a control period > 0");
  HistoryLayout l;
  l.control_period = control_period;
  l.fine_stride = ceil_ratio(kFineRowPeriod / control_period);
  const double fine_row = control_period * static_cast<double>(l.fine_stride);  // [s] between fine rows
  l.coarse_stride = l.fine_stride * ceil_ratio(kCoarseRowPeriod / fine_row);
  const double coarse_row = control_period * static_cast<double>(l.coarse_stride);
  l.fine_rows = rows_for(kFineSeconds + kTierMargin, fine_row, kMaxFineRows);
  l.coarse_rows = rows_for(kCoarseSeconds + kTierMargin, coarse_row, kMaxCoarseRows);
  return l;
}

SessionHistory::Track::Track(RobotId id, const HistoryLayout& layout)
    : robot(id), fine(layout.fine_stride, layout.fine_rows), coarse(layout.coarse_stride, layout.coarse_rows) {}

SessionHistory::SessionHistory(double control_period) : layout_(HistoryLayout::for_period(control_period)) {}

void SessionHistory::poll(const SampleSource& source, std::vector<StampedSample>& scratch) {
  std::vector<RobotId> robots = source.robots();
  if (robots.size() > tracks_.size()) robots.resize(tracks_.size());
  std::vector<std::unique_ptr<Track>> gone;  // freed after the lock
  {
    const std::lock_guard lock(mutex_);
    for (auto& t : tracks_)
      if (t && std::find(robots.begin(), robots.end(), t->robot) == robots.end()) gone.push_back(std::move(t));
  }
  for (const RobotId robot : robots) {
    auto it = std::find_if(tracks_.begin(), tracks_.end(), [&](const auto& t) { return t && t->robot == robot; });
    if (it == tracks_.end()) {
      auto fresh = std::make_unique<Track>(robot, layout_);  // the rows are allocated here, outside the lock
      const std::lock_guard lock(mutex_);
      it = std::find(tracks_.begin(), tracks_.end(), nullptr);
      *it = std::move(fresh);
    }
    record(**it, source, scratch);
  }
}

void SessionHistory::record(Track& track, const SampleSource& source, std::vector<StampedSample>& scratch) {
  for (int chunk = 0; chunk < kMaxChunksPerPoll; ++chunk) {
    scratch.clear();
    RingRead read = source.copy_since(track.robot, track.next_step, scratch, kChunk);
    if (read.run == 0) return;  // gone since robots()
    const bool restart = read.run != track.run;
    if (restart) {  // a new run (or the first read): from its first step
      scratch.clear();
      read = source.copy_since(track.robot, 0, scratch, kChunk);
    }
    encoded_.clear();
    for (const StampedSample& s : scratch)
      if (s.robot == track.robot) encoded_.push_back({s.sample.step, encode_row(s.sample)});
    {
      const std::lock_guard lock(mutex_);
      if (restart) {
        track.fine.clear();
        track.coarse.clear();
        track.run = read.run;
      }
      for (const TierRow& r : encoded_) {
        track.fine.push(r.step, r.row);
        track.coarse.push(r.step, r.row);
      }
      track.next_step = read.next_step;
    }
    missed_.fetch_add(read.missed, std::memory_order_relaxed);
    if (read.copied < kChunk) return;
  }
}

HistoryCopy SessionHistory::copy(RobotId robot, std::int64_t from) const {
  HistoryCopy out;
  const std::lock_guard lock(mutex_);
  for (const auto& t : tracks_)
    if (t && t->robot == robot && t->run != 0) {
      out.found = true;
      out.run = t->run;
      out.next_step = t->next_step;
      t->fine.copy(from, t->next_step, out.fine);
      t->coarse.copy(from, t->next_step, out.coarse);
    }
  return out;
}

std::size_t SessionHistory::bytes() const {
  const std::lock_guard lock(mutex_);
  std::size_t total = 0;
  for (const auto& t : tracks_)
    if (t) total += t->fine.bytes() + t->coarse.bytes();
  return total;
}

}  // namespace psplab::live
