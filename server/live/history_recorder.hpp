#pragma once
// The history recorder: one thread for every session of the server (the main one and each
// student's) that polls their sample rings every `period` (100 ms: a student's 4 s ring at the
// fastest real-time speed, 10×, lasts 0.4 s) and records what is new into each session's
// SessionHistory. The simulation thread keeps no history and never waits for it.
//
// Sessions come and go: add() registers one, and its Registration's end (reset() or destruction)
// unregisters it, waiting for a poll of that session in progress, so the recorder never reads a
// session after its registration ended: end the registration before freeing the session.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/live/live_session.hpp"
#include "server/live/session_history.hpp"

namespace psplab::live {

/// [ms] between two polls of every session.
inline constexpr std::chrono::milliseconds kHistoryPollPeriod{100};

/// One session's figures, for /metrics.
struct HistoryFigures {
  std::string name;          ///< the name it was registered under ("main", a student session's id)
  std::size_t bytes = 0;     ///< SessionHistory::bytes()
  std::uint64_t missed = 0;  ///< SessionHistory::missed()
};

class HistoryRecorder {
 public:
  /// `log`: one line when a poll fails (it goes on with the next session and the next period).
  explicit HistoryRecorder(std::function<void(const std::string&)> log,
                           std::chrono::milliseconds period = kHistoryPollPeriod);
  /// Stops the thread. Registrations may outlive the recorder (they are no longer polled).
  ~HistoryRecorder();
  HistoryRecorder(const HistoryRecorder&) = delete;
  HistoryRecorder& operator=(const HistoryRecorder&) = delete;

  /// A registered session: its history, and the end of its registration.
  class Registration {
   public:
    Registration() = default;
    Registration(Registration&&) noexcept = default;
    Registration& operator=(Registration&& other) noexcept;
    ~Registration() { reset(); }
    /// The session's history (valid until the registration ends).
    const SessionHistory& history() const;
    /// Ends the registration: waits for a poll of the session in progress; afterwards the
    /// recorder never reads its source again. Idempotent.
    void reset();

   private:
    friend class HistoryRecorder;
    struct Entry;
    struct Shared;
    Registration(std::shared_ptr<Shared> shared, std::shared_ptr<Entry> entry);
    std::shared_ptr<Shared> shared_;
    std::shared_ptr<Entry> entry_;
  };

  /// Registers `source` (whose control period is `control_period` [s]) under `name`; it is
  /// polled from the next poll on, until the registration ends.
  Registration add(std::string name, std::unique_ptr<SampleSource> source, double control_period);
  /// Registers a live session (it must stay alive until the registration ends).
  Registration add(std::string name, const LiveSession& session);

  /// Starts the thread ("psplab-history"): a poll every period until destruction. Call once.
  void start();
  /// Polls every registered session once, now (the thread's pass; also for tests and tools).
  void poll_once();

  /// Every registered session's figures, in the order of registration.
  std::vector<HistoryFigures> figures() const;
  /// Passes over every session since the start.
  std::uint64_t polls() const;
  std::chrono::milliseconds period() const { return period_; }

 private:
  void run();

  std::function<void(const std::string&)> log_;
  std::chrono::milliseconds period_;
  std::shared_ptr<Registration::Shared> shared_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace psplab::live
