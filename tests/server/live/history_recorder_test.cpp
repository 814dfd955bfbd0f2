#include "server/live/history_recorder.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <future>
#include <thread>

#include "tests/server/live/history_testing.hpp"
#include "tests/server/live/live_testing.hpp"

namespace psplab::live {
namespace {

using namespace std::chrono_literals;
using testing::ok;
using testing::RingSource;

void quiet(const std::string&) {}

/// A source whose reads block until released, counting them (to catch a poll in progress).
class BlockingSource final : public SampleSource {
 public:
  std::vector<RobotId> robots() const override { return {kMainRobot}; }
  RingRead copy_since(RobotId, std::int64_t since, std::vector<StampedSample>&, std::size_t) const override {
    std::unique_lock lock(mutex_);
    ++reads_;
    reading_.notify_all();
    released_.wait(lock, [this] { return open_; });
    return RingRead{0, since, 0, 0};
  }
  void wait_for_a_read() const {
    std::unique_lock lock(mutex_);
    reading_.wait(lock, [this] { return reads_ > 0; });
  }
  void release() {
    const std::lock_guard lock(mutex_);
    open_ = true;
    released_.notify_all();
  }
  int reads() const {
    const std::lock_guard lock(mutex_);
    return reads_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable reading_, released_;
  mutable int reads_ = 0;
  bool open_ = false;
};

TEST(HistoryRecorder, APollRecordsEveryRegisteredSession) {
  HistoryRecorder recorder(quiet);
  auto a = std::make_unique<RingSource>();
  auto b = std::make_unique<RingSource>();
  RingSource& ra = *a;
  RingSource& rb = *b;
  ra.begin_run(kMainRobot);
  rb.begin_run(kMainRobot);
  ra.step(kMainRobot, 100);
  rb.step(kMainRobot, 300);
  const HistoryRecorder::Registration first = recorder.add("main", std::move(a), 1e-3);
  const HistoryRecorder::Registration second = recorder.add("3f9c0a1b", std::move(b), 1e-3);
  recorder.poll_once();
  EXPECT_EQ(first.history().copy(kMainRobot, 0).fine.size(), 100u);
  EXPECT_EQ(second.history().copy(kMainRobot, 0).fine.size(), 300u);
  EXPECT_EQ(recorder.polls(), 1u);
  const std::vector<HistoryFigures> figures = recorder.figures();
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].name, "main");
  EXPECT_EQ(figures[1].name, "3f9c0a1b");
  EXPECT_EQ(figures[0].bytes, HistoryLayout::for_period(1e-3).robot_bytes());
  EXPECT_LE(figures[1].bytes, kHistoryBudgetBytes);
}

TEST(HistoryRecorder, AnEndedRegistrationIsNoLongerPolled) {
  HistoryRecorder recorder(quiet);
  auto source = std::make_unique<RingSource>();
  RingSource& ring = *source;
  ring.begin_run(kMainRobot);
  HistoryRecorder::Registration r = recorder.add("gone", std::move(source), 1e-3);
  r.reset();
  r.reset();  // idempotent
  recorder.poll_once();
  EXPECT_TRUE(recorder.figures().empty());
  EXPECT_THROW(r.history(), std::logic_error);
}

TEST(HistoryRecorder, RemovalWaitsForAPollInProgressAndNothingReadsTheSourceAfter) {
  HistoryRecorder recorder(quiet);
  auto blocking = std::make_unique<BlockingSource>();
  BlockingSource& source = *blocking;
  auto registration = std::make_unique<HistoryRecorder::Registration>(recorder.add("s", std::move(blocking), 1e-3));
  std::thread poller([&] { recorder.poll_once(); });
  source.wait_for_a_read();  // the poll is inside the source now
  std::atomic<bool> removed{false};
  std::thread remover([&] {
    registration.reset();  // ends the registration and frees it, with the source
    removed = true;
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(removed) << "the removal waits for the poll that reads the session";
  const int reads = source.reads();
  source.release();
  remover.join();
  poller.join();
  EXPECT_TRUE(removed);
  EXPECT_EQ(reads, 1);
  recorder.poll_once();  // would read freed memory (ASan) if the source were still listed
  EXPECT_TRUE(recorder.figures().empty());
}

TEST(HistoryRecorder, ItsThreadRecordsALiveSessionAndARegistrationMayOutliveIt) {
  LiveSession session(testing::paused_config());
  session.start();
  HistoryRecorder::Registration registration;
  {
    HistoryRecorder recorder(quiet, 10ms);
    registration = recorder.add("main", session);
    recorder.start();
    ok(session, StepN{1200});
    ok(session, AddGhost{"pid", {}});
    ok(session, StepN{300});
    const auto recorded = [&](RobotId robot) { return registration.history().copy(robot, 0).fine.size(); };
    for (int k = 0; k < 500 && (recorded(kMainRobot) < 1500 || recorded(1) < 300); ++k)
      std::this_thread::sleep_for(10ms);  // a poll may read the main robot before the ghost's last steps
    EXPECT_GT(recorder.polls(), 0u);
  }  // the recorder stops; the registration ends later
  const HistoryCopy main = registration.history().copy(kMainRobot, 0);
  ASSERT_EQ(main.fine.size(), 1500u);
  EXPECT_EQ(main.coarse.size(), 15u);
  const HistoryCopy ghost = registration.history().copy(1, 0);
  ASSERT_EQ(ghost.fine.size(), 300u);
  EXPECT_EQ(ghost.fine.front().step, 1200) << "the ghost's history starts when it was added";
  registration.reset();
  session.stop();
}

}  // namespace
}  // namespace psplab::live
