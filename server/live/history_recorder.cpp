#include "server/live/history_recorder.hpp"

#include <pthread.h>

#include <algorithm>
#include <stdexcept>

namespace psplab::live {
namespace {

/// A live session as the history reads it.
class LiveSource final : public SampleSource {
 public:
  explicit LiveSource(const LiveSession& session) : session_(session) {}
  std::vector<RobotId> robots() const override {
    std::vector<RobotId> ids;
    for (const RobotStatus& r : session_.state().robots) ids.push_back(r.robot);
    return ids;
  }
  RingRead copy_since(RobotId robot, std::int64_t since, std::vector<StampedSample>& out,
                      std::size_t max) const override {
    return session_.copy_since(robot, since, out, max);
  }

 private:
  const LiveSession& session_;
};

}  // namespace

/// One registered session.
struct HistoryRecorder::Registration::Entry {
  Entry(std::string n, std::unique_ptr<SampleSource> s, double control_period)
      : name(std::move(n)), source(std::move(s)), history(control_period) {}
  std::string name;
  std::unique_ptr<SampleSource> source;  ///< null once the registration ended
  SessionHistory history;
  std::mutex polling;  ///< held by a poll of this session; the registration's end takes it
};

/// The registered sessions, shared by the recorder and its registrations.
struct HistoryRecorder::Registration::Shared {
  mutable std::mutex mutex;
  std::vector<std::shared_ptr<Entry>> entries;  ///< in the order of registration
  std::uint64_t polls = 0;
};

HistoryRecorder::Registration::Registration(std::shared_ptr<Shared> shared, std::shared_ptr<Entry> entry)
    : shared_(std::move(shared)), entry_(std::move(entry)) {}

HistoryRecorder::Registration& HistoryRecorder::Registration::operator=(Registration&& other) noexcept {
  if (this != &other) {
    reset();
    shared_ = std::move(other.shared_);
    entry_ = std::move(other.entry_);
  }
  return *this;
}

const SessionHistory& HistoryRecorder::Registration::history() const {
  if (!entry_) throw std::logic_error("the history registration has ended");
  return entry_->history;
}

void HistoryRecorder::Registration::reset() {
  if (!entry_) return;
  {
    const std::lock_guard lock(shared_->mutex);
    std::erase(shared_->entries, entry_);
  }
  std::unique_ptr<SampleSource> source;
  {
    const std::lock_guard lock(entry_->polling);  // a poll of it in progress ends first
    source = std::move(entry_->source);
  }
  entry_.reset();
  shared_.reset();
}

HistoryRecorder::HistoryRecorder(std::function<void(const std::string&)> log, std::chrono::milliseconds period)
    : log_(std::move(log)), period_(period), shared_(std::make_shared<Registration::Shared>()) {}

HistoryRecorder::~HistoryRecorder() {
  {
    const std::lock_guard lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

HistoryRecorder::Registration HistoryRecorder::add(std::string name, std::unique_ptr<SampleSource> source,
                                                   double control_period) {
  auto entry = std::make_shared<Registration::Entry>(std::move(name), std::move(source), control_period);
  const std::lock_guard lock(shared_->mutex);
  shared_->entries.push_back(entry);
  return Registration(shared_, std::move(entry));
}

HistoryRecorder::Registration HistoryRecorder::add(std::string name, const LiveSession& session) {
  return add(std::move(name), std::make_unique<LiveSource>(session), session.view()->simulation.control_period);
}

void HistoryRecorder::start() {
  if (thread_.joinable()) throw std::logic_error("the history recorder runs already");
  thread_ = std::thread([this] { run(); });
  pthread_setname_np(thread_.native_handle(), "psplab-history");  // for top -H and /proc/PID/task/*/comm
}

void HistoryRecorder::run() {
  std::unique_lock lock(stop_mutex_);
  while (!stop_cv_.wait_for(lock, period_, [this] { return stopping_; })) {
    lock.unlock();
    poll_once();
    lock.lock();
  }
}

void HistoryRecorder::poll_once() {
  std::vector<std::shared_ptr<Registration::Entry>> entries;
  {
    const std::lock_guard lock(shared_->mutex);
    entries = shared_->entries;
  }
  std::vector<StampedSample> scratch;
  for (const auto& e : entries) {
    const std::lock_guard lock(e->polling);
    if (!e->source) continue;  // its registration ended after the list was taken
    try {
      e->history.poll(*e->source, scratch);
    } catch (const std::exception& ex) {
      log_("history of session " + e->name + ": poll failed: " + ex.what());
    }
  }
  const std::lock_guard lock(shared_->mutex);
  ++shared_->polls;
}

std::vector<HistoryFigures> HistoryRecorder::figures() const {
  std::vector<std::shared_ptr<Registration::Entry>> entries;
  {
    const std::lock_guard lock(shared_->mutex);
    entries = shared_->entries;
  }
  std::vector<HistoryFigures> out;
  for (const auto& e : entries) out.push_back({e->name, e->history.bytes(), e->history.missed()});
  return out;
}

std::uint64_t HistoryRecorder::polls() const {
  const std::lock_guard lock(shared_->mutex);
  return shared_->polls;
}

}  // namespace psplab::live
