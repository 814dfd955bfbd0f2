#pragma once
// The store's writes of a running server, on a thread of their own: checkpoints, sessions created
// and removed, challenges, the library. Whoever posts a job never waits on the disk (the real-time
// thread never posts: the live sessions' workers and the server's threads do); call() is for an
// HTTP handler that needs the answer (the library's routes), and waits for the jobs before it.
// Every use of the Store of a running server goes through here, so one thread alone uses it.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>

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
  /// Runs `f(store)` on the writer's thread after the jobs posted before, and returns its result or
  /// rethrows what it threw (not counted as a failure). Never call it from a job (the writer's thread).
  template <class F>
  std::invoke_result_t<F&, Store&> call(F f) {
    using Result = std::invoke_result_t<F&, Store&>;
    auto task = std::make_shared<std::packaged_task<Result(Store&)>>(std::move(f));
    std::future<Result> result = task->get_future();
    post([task](Store& s) { (*task)(s); });
    return result.get();
  }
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
