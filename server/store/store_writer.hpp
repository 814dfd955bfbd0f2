#pragma once
// The store's writes of a running server, on a thread of their own: checkpoints, sessions created
// and removed, challenges, the library. Whoever posts a job never waits on the disk (the real-time
// thread never posts: the live sessions' workers and the server's threads do); call() is for an
// HTTP handler that needs the answer (the library's routes), and waits for the jobs before it.
// Every use of the Store of a running server goes through here, so one thread alone uses it.
#include <chrono>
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

/// The longest a run of the same failure goes unlogged.
inline constexpr auto kFailureLogPeriod = std::chrono::seconds(10);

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
  /// rethrows what it threw. A StoreError is also counted as a failure (the store failed), anything
  /// else is the caller's alone; a call that succeeds does not end failing() (it may only have read).
  /// Never call it from a job (the writer's thread).
  template <class F>
  std::invoke_result_t<F&, Store&> call(F f) {
    using Result = std::invoke_result_t<F&, Store&>;
    auto promise = std::make_shared<std::promise<Result>>();
    std::future<Result> result = promise->get_future();
    enqueue(
        [promise, f = std::move(f)](Store& s) mutable {
          try {
            if constexpr (std::is_void_v<Result>) {
              f(s);
              promise->set_value();
            } else {
              promise->set_value(f(s));
            }
          } catch (const StoreError&) {
            promise->set_exception(std::current_exception());
            throw;
          } catch (...) {
            promise->set_exception(std::current_exception());
          }
        },
        false);
    return result.get();
  }
  /// Returns once every job posted before the call has run.
  void flush();
  /// Jobs that threw so far.
  std::uint64_t failures() const;
  /// The last job threw (a full disk, a store gone read-only): true until a job succeeds again.
  bool failing() const;

 private:
  /// A job that succeeds ends failing() when `clears_failing` (a posted write, not a call).
  struct Queued {
    Job job;
    bool clears_failing = true;
  };
  void enqueue(Job job, bool clears_failing);
  void run();
  /// Counts and logs one job's outcome ("" = it succeeded); under mutex_.
  void note_outcome(const std::string& failure, bool clears_failing);

  Store& store_;
  std::function<void(const std::string&)> log_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Queued> jobs_;
  std::uint64_t posted_ = 0, done_ = 0, failures_ = 0;
  bool stopping_ = false, failing_ = false;
  // A failure is logged when it is the first of a run of failures or another message than the last
  // logged, else at most every kFailureLogPeriod with the count since (a full disk fails every write).
  std::string logged_failure_;
  std::chrono::steady_clock::time_point logged_at_{};
  std::uint64_t unlogged_failures_ = 0;
  std::thread thread_;
};

}  // namespace psplab::store
