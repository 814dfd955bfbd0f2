#pragma once
// The store's writes of a running server, on a thread of their own: checkpoints, sessions created
// and removed, challenges. Whoever posts a job never waits on the disk (the real-time thread never
// posts: the live sessions' workers and the server's threads do).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "server/store/store.hpp"

namespace psplab::store {

class StoreWriter {
 public:
  using Job = std::function<void(Store&)>;
  /// Starts the thread; `log` gets a line for every job that fails (the writer goes on).
  StoreWriter(Store& store, std::function<void(const std::string&)> log);
  /// Runs every job still queued, then stops the thread.
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  /// Queues `job`; jobs run in the order they were posted.
  void post(Job job);
  /// Returns once every job posted before the call has run.
  void flush();
  /// Jobs that threw so far.
  std::uint64_t failures() const;

 private:
  void run();

  Store& store_;
  std::function<void(const std::string&)> log_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  std::uint64_t posted_ = 0, done_ = 0, failures_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace psplab::store
