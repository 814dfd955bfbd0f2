#pragma once
// What keeps psplab serve's sessions in the store (server/store, `--data DIR`): a thread that,
// every kScanPeriod, checkpoints each session (the main one and every student's) that has stepped
// most of a checkpoint interval or changed since its last checkpoint. A checkpoint is a Fork
// command (the loop copies its robots at a step boundary, nothing more) and an ExportScenario
// command; the worker of the session hands both to the store's writer, whose thread serialises and
// writes them: nothing in the real-time step waits on the disk. It also keeps the class's meta (the
// class code, the gains lock) and the challenge's results, and at SIGTERM writes a final checkpoint
// of everything (checkpoint_all()).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "server/classroom/classroom.hpp"
#include "server/live/live_session.hpp"
#include "server/store/store_writer.hpp"

namespace psplab::classroom {

/// How often the keeper looks at the sessions.
inline constexpr auto kScanPeriod = std::chrono::milliseconds(50);

/// What the keeper needs; everything outlives it.
struct KeeperContext {
  Classroom& classroom;  ///< the sessions (the main one first) and the class's meta
  store::StoreWriter& writer;
  /// Simulated time between a running session's checkpoints [s] (--checkpoint-interval): a crash
  /// loses at most this much.
  double interval_s = 1.0;
  std::function<void(const std::string&)> log;
};

class SessionKeeper {
 public:
  /// Starts the thread.
  explicit SessionKeeper(KeeperContext context);
  /// Stops the thread and waits for the checkpoints under way.
  ~SessionKeeper();
  SessionKeeper(const SessionKeeper&) = delete;
  SessionKeeper& operator=(const SessionKeeper&) = delete;

  /// Checkpoints every session now and returns once the store has them (SIGTERM). Returns how many
  /// sessions it wrote.
  std::size_t checkpoint_all();
  /// Checkpoints `member` now (a session just made) and runs `then` once the store holds it (with
  /// nullopt), once the store failed to write it (with the refusal naming the store), or once the
  /// checkpoint could not be taken (the session stopped: nullopt).
  void keep_now(const Member& member, Kept then);
  /// A student session was removed: its row goes, and a checkpoint of it under way is dropped.
  void forget(const std::string& id);
  /// Checkpoints written so far (for the log and the tests).
  std::uint64_t written() const { return written_.load(); }

 private:
  /// One session as the keeper follows it.
  struct Followed {
    std::int64_t step = -1;       ///< step of its last checkpoint (−1: none yet)
    std::uint64_t event_seq = 0;  ///< its last event then
    bool in_flight = false;       ///< a checkpoint of it is under way
  };
  void run();
  std::vector<Member> targets() const;
  /// Starts a checkpoint of `t` when it is due (or always, with `force`); `done` runs once it is
  /// written or dropped, with the refusal when the store failed. Returns whether one was started.
  bool checkpoint(const Member& t, bool force, Kept done = {});
  void keep_class();

  KeeperContext context_;
  std::int64_t due_steps_ = 1;  ///< steps since the last checkpoint that make the next one due
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Followed> followed_;
  std::set<std::string> forgotten_;
  std::string class_state_;      ///< the class meta last written
  std::string challenge_state_;  ///< the challenge results last written
  std::size_t in_flight_ = 0;
  std::atomic<std::uint64_t> written_{0};
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace psplab::classroom
