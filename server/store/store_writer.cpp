#include "server/store/store_writer.hpp"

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

void StoreWriter::post(Job job) {
  {
    const std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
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

void StoreWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, and everything ran
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    std::string failure;
    try {
      job(store_);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (!failure.empty() && log_) log_("store: a write failed: " + failure);
    lock.lock();
    ++done_;
    if (!failure.empty()) ++failures_;
    changed_.notify_all();
  }
}

}  // namespace psplab::store
