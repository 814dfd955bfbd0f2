#include "server/store/store_writer.hpp"

#include <utility>

namespace psplab::store {

StoreWriter::StoreWriter(Store& store, std::function<void(const std::string&)> log)
    : store_(store), log_(std::move(log)), thread_([this] { run(); }) {}

StoreWriter::~StoreWriter() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void StoreWriter::post(Job job) { enqueue(std::move(job), true); }

void StoreWriter::enqueue(Job job, bool clears_failing) {
  {
    const std::lock_guard lock(mutex_);
    jobs_.push_back({std::move(job), clears_failing});
    ++posted_;
  }
  changed_.notify_all();
}

void StoreWriter::flush() {
  std::unique_lock lock(mutex_);
  const std::uint64_t target = posted_;
  changed_.wait(lock, [&] { return done_ >= target; });
}

std::uint64_t StoreWriter::failures() const {
  const std::lock_guard lock(mutex_);
  return failures_;
}

bool StoreWriter::failing() const {
  const std::lock_guard lock(mutex_);
  return failing_;
}

void StoreWriter::note_outcome(const std::string& failure, bool clears_failing) {
  if (failure.empty() && !clears_failing) return;
  const bool was_failing = std::exchange(failing_, !failure.empty());
  if (failure.empty()) {
    if (was_failing && log_) log_("store: writes succeed again");
    logged_failure_.clear();
    unlogged_failures_ = 0;
    return;
  }
  ++failures_;
  const auto now = std::chrono::steady_clock::now();
  if (was_failing && failure == logged_failure_ && now - logged_at_ < kFailureLogPeriod) {
    ++unlogged_failures_;
    return;
  }
  if (log_)
    log_("store: a write failed: " + failure +
         (unlogged_failures_ ? " (and " + std::to_string(unlogged_failures_) + " more since the last line)" : ""));
  logged_failure_ = failure;
  logged_at_ = now;
  unlogged_failures_ = 0;
}

void StoreWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, and everything ran
    Queued next = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    std::string failure;
    try {
      next.job(store_);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    lock.lock();
    ++done_;
    note_outcome(failure, next.clears_failing);
    changed_.notify_all();
  }
}

}  // namespace psplab::store
